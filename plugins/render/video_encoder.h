// H.264 video files with FFmpeg's libraries (no ffmpeg program):
//
//   RGB24 or RGBA frame => libyuv (BT.601, limited range) => yuv420p => libavcodec (libx264)
//     => libavformat (MP4)
//
// (libswscale converts instead when EncoderSettings::converter says so: the naive loop of
// tools/bench_render.cc, and a check of libyuv's colours.)
//
// Frame k gets pts = k in a time base of 1/fps, and lasts one tick, so the file
// lasts frames / fps. The file is written under a temporary name (base/atomic_file.h)
// and renamed to NAME by finish(); destroyed unfinished, the encoder removes it.
#pragma once

#include <memory>
#include <string>

#include "plugins/render/frame_pixels.h"

extern "C" {
struct AVFormatContext;
struct AVCodecContext;
struct AVFrame;
struct AVPacket;
struct SwsContext;
}

namespace gymsim {

// Throws std::invalid_argument unless width x height is a positive, even size
// (H.264 in yuv420p halves both for the chroma planes).
void validate_frame_size(int width, int height);

struct EncoderSettings {
  int width = 1280, height = 720;         // [pixels], even
  int fps = 60;                           // frames per second; the time base is 1/fps
  std::string preset = "medium";          // libx264's speed/size trade-off
  std::string tune;                       // libx264 tuning ("animation" suits flat colours)
  int crf = 23;                           // libx264's constant quality (0 lossless .. 51)
  int threads = 0;                        // encoder threads (0: the codec's choice)
  FramePixels pixels = FramePixels::rgb;  // what add_frame is given
  std::string converter = "libyuv";       // RGB => yuv420p: libyuv, or swscale (libswscale)

  void validate() const;  // throws std::invalid_argument
};

struct AvFormatDeleter {
  void operator()(AVFormatContext* fc) const;  // closes the file and frees the context
};
struct AvCodecDeleter {
  void operator()(AVCodecContext* c) const;
};
struct AvFrameDeleter {
  void operator()(AVFrame* f) const;
};
struct AvPacketDeleter {
  void operator()(AVPacket* p) const;
};
struct SwsDeleter {
  void operator()(SwsContext* s) const;
};

// Throws std::invalid_argument unless libavformat knows a container for PATH's extension.
void check_video_path(const std::string& path);

class VideoEncoder {
 public:
  // Opens a temporary of PATH (base/atomic_file.h); the container follows PATH's extension (.mp4,
  // .mkv, ...). Throws std::runtime_error "cannot write PATH: reason" (unwritable path, no H.264
  // encoder) or std::invalid_argument for bad settings.
  VideoEncoder(std::string path, const EncoderSettings& settings);
  ~VideoEncoder();
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  // Encodes one frame of width * height pixels laid out as settings.pixels says; bottom_up: rows
  // run from the bottom of the picture (OpenGL's order, as glReadPixels gives them).
  void add_frame(const unsigned char* pixels, bool bottom_up = true);
  size_t frame_bytes() const;
  // Flushes the encoder, writes the trailer, closes and renames into place.
  void finish();

  long frames() const { return frames_; }
  const std::string& path() const { return path_; }
  std::string encoder_name() const;

 private:
  void write_packets(bool flushing);
  [[noreturn]] void fail(const std::string& what, int error) const;

  std::string path_, partial_;
  EncoderSettings settings_;
  // destroyed in reverse order: scaler, packet, frame, codec, file
  std::unique_ptr<AVFormatContext, AvFormatDeleter> format_;
  std::unique_ptr<AVCodecContext, AvCodecDeleter> codec_;
  std::unique_ptr<AVFrame, AvFrameDeleter> frame_;
  std::unique_ptr<AVPacket, AvPacketDeleter> packet_;
  std::unique_ptr<SwsContext, SwsDeleter> sws_;  // converter = swscale only
  int stream_index_ = 0;
  long frames_ = 0;
  bool finished_ = false;
};

}  // namespace gymsim
