// The video encoder's colours: a frame of flat colour blocks, given as RGB or RGBA, bottom row
// first or top row first, converted by libyuv or libswscale, reads back (decoded by libavcodec,
// converted back by libswscale) as the colours it was given. A swapped channel, a flipped or
// shifted row order, or a wrong stride moves a block's colour by tens to hundreds of levels.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "plugins/render/video_encoder.h"
#include "tests/support/temp_dir.h"
#include "tests/support/video_reader.h"

namespace gymsim {
namespace {

constexpr int kWidth = 128, kHeight = 64, kBlock = 32;  // 4 x 2 blocks, on the macroblock grid

// block (bx, by), by counted from the top of the picture: eight distinct colours, no two
// alike under any swap of channels
std::array<int, 3> block_colour(int bx, int by) {
  static const int colours[8][3] = {{220, 40, 30},  {30, 200, 60},  {40, 60, 210}, {230, 210, 40},
                                    {200, 40, 190}, {40, 190, 200}, {120, 80, 20}, {240, 240, 240}};
  const int* c = colours[by * (kWidth / kBlock) + bx];
  return {c[0], c[1], c[2]};
}

// the frame's bytes in `pixels`' layout, rows from the bottom or from the top
std::vector<unsigned char> frame(FramePixels pixels, bool bottom_up) {
  const int bytes = bytes_per_pixel(pixels);
  std::vector<unsigned char> f(frame_bytes(pixels, kWidth, kHeight), 7);  // alpha: anything
  for (int row = 0; row < kHeight; ++row) {
    const int y = bottom_up ? kHeight - 1 - row : row;  // from the top
    for (int x = 0; x < kWidth; ++x) {
      const std::array<int, 3> c = block_colour(x / kBlock, y / kBlock);
      for (int k = 0; k < 3; ++k)
        f[static_cast<size_t>(bytes) * (row * kWidth + x) + k] = static_cast<unsigned char>(c[k]);
    }
  }
  return f;
}

class VideoColours : public ::testing::TestWithParam<std::tuple<FramePixels, bool, std::string>> {};

TEST_P(VideoColours, FlatBlocksReadBackAsTheirColours) {
  const auto [pixels, bottom_up, converter] = GetParam();
  testing::TempDir dir;
  const std::string path = (dir.path() / "blocks.mp4").string();
  EncoderSettings es;
  es.width = kWidth;
  es.height = kHeight;
  es.fps = 10;
  es.pixels = pixels;
  es.converter = converter;
  {
    VideoEncoder encoder(path, es);
    EXPECT_EQ(encoder.frame_bytes(), frame_bytes(pixels, kWidth, kHeight));
    const std::vector<unsigned char> f = frame(pixels, bottom_up);
    for (int i = 0; i < 5; ++i) encoder.add_frame(f.data(), bottom_up);
    encoder.finish();
  }
  const testing::VideoInfo video = testing::read_video(path, true);
  ASSERT_EQ(video.frames, 5);
  // each block's inside (4 pixels from its edges, where chroma subsampling and the codec's
  // blocking do not reach), averaged: within 4 levels of its colour. The round trip through
  // BT.601 limited range and back rounds twice (<= 2 levels), H.264 at crf 23 on flat blocks
  // adds about 1.
  const std::vector<unsigned char>& rgb = video.rgb.back();
  for (int by = 0; by < kHeight / kBlock; ++by) {
    for (int bx = 0; bx < kWidth / kBlock; ++bx) {
      std::array<double, 3> mean{};
      int n = 0;
      for (int y = by * kBlock + 4; y < (by + 1) * kBlock - 4; ++y) {
        for (int x = bx * kBlock + 4; x < (bx + 1) * kBlock - 4; ++x, ++n) {
          for (int k = 0; k < 3; ++k) mean[k] += rgb[3 * static_cast<size_t>(y * kWidth + x) + k];
        }
      }
      const std::array<int, 3> want = block_colour(bx, by);
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(mean[k] / n, want[k], 4.0) << "block " << bx << "," << by << " channel " << k;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(LayoutsAndConverters, VideoColours,
                         ::testing::Combine(::testing::Values(FramePixels::rgb, FramePixels::rgba),
                                            ::testing::Bool(),
                                            ::testing::Values("libyuv", "swscale")));

TEST(VideoEncoderSettings, AnUnknownConverterIsRefused) {
  EncoderSettings es;
  es.converter = "ffmpeg";
  EXPECT_THROW(es.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace gymsim
