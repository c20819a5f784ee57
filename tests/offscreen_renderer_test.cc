// Reading a picture back: RGBA (the off-screen buffer's own layout, read without conversion,
// what the video takes) holds the same colours as RGB (MuJoCo's mjr_readPixels), with and
// without multisampling.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "plugins/mujoco/chain.h"
#include "plugins/mujoco/mujoco_handles.h"
#include "plugins/render/offscreen_renderer.h"
#include "tests/support/test_support.h"

namespace gymsim {
namespace {

class ReadPixels : public ::testing::TestWithParam<int> {};

TEST_P(ReadPixels, RgbaHoldsTheColoursRgbHolds) {
  const ModelPtr m = load_model(testing::model_path("gymnast-grm1.xml"));
  RenderSettings settings;
  settings.width = 320, settings.height = 240;  // rows of 960 bytes: no GL row padding either
  settings.samples = GetParam();
  OffscreenRenderer renderer(m.get(), inspect_chain(m.get()), settings);
  Eigen::VectorXd q(3);
  q << 2.1, 0.4, -0.3;
  renderer.draw(q);
  std::vector<unsigned char> rgb(renderer.frame_bytes()),
      rgba(renderer.frame_bytes(FramePixels::rgba));
  ASSERT_EQ(rgba.size(), 4 * rgb.size() / 3);
  renderer.read(rgb.data());
  renderer.read(rgba.data(), FramePixels::rgba);
  size_t differing = 0, coloured = 0;
  for (size_t i = 0; i < rgb.size() / 3; ++i) {
    for (int c = 0; c < 3; ++c) differing += rgb[3 * i + c] != rgba[4 * i + c];
    coloured += rgb[3 * i] != rgb[3 * i + 2];  // the picture is not grey: a swap would show
  }
  EXPECT_EQ(differing, 0u);
  EXPECT_GT(coloured, rgb.size() / 30);
}

INSTANTIATE_TEST_SUITE_P(Multisamples, ReadPixels, ::testing::Values(0, 4));

}  // namespace
}  // namespace gymsim
