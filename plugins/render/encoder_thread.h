// Frames from the drawing thread to an encoder thread: a fixed pool of frame buffers cycling
// free -> drawn -> encoded -> free. The GL context stays on the drawing thread; the encoder
// thread only converts and encodes pixels.
#pragma once

#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "plugins/render/video_encoder.h"

namespace gymsim {

class EncoderThread {
 public:
  // `depth` buffers of frame_bytes each; the thread starts at once
  EncoderThread(VideoEncoder& encoder, size_t frame_bytes, int depth);
  ~EncoderThread();  // encodes what was submitted, then stops the thread
  EncoderThread(const EncoderThread&) = delete;
  EncoderThread& operator=(const EncoderThread&) = delete;

  // a free buffer to draw into (waits for the encoder); rethrows its error
  unsigned char* acquire();
  // the buffer last acquired is ready for the encoder
  void submit();
  // waits until every submitted frame is encoded; rethrows the encoder's error
  void drain();

 private:
  void run();

  VideoEncoder& encoder_;
  std::vector<std::vector<unsigned char>> buffers_;
  std::deque<size_t> free_, drawn_;
  size_t current_ = 0;
  bool busy_ = false, stop_ = false;
  std::exception_ptr error_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::thread thread_;
};

}  // namespace gymsim
