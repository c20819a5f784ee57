// Reading a video back with libavformat/libavcodec: what a player sees (codec,
// size, frame count, duration) and, if asked, the decoded frames as RGB.
#pragma once

#include <string>
#include <vector>

namespace gymsim::testing {

struct VideoInfo {
  std::string codec;    // e.g. "h264"
  std::string pix_fmt;  // e.g. "yuv420p"
  int width = 0, height = 0;
  long frames = 0;                              // frames decoded
  double duration = 0;                          // the container's duration [s]
  double fps = 0;                               // the stream's average frame rate
  std::vector<std::vector<unsigned char>> rgb;  // decoded frames, rows from the top (keep_frames)
};

// Throws std::runtime_error "cannot read PATH: reason".
VideoInfo read_video(const std::string& path, bool keep_frames = false);

}  // namespace gymsim::testing
