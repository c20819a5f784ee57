#include "plugins/render/encoder_thread.h"

namespace gymsim {

EncoderThread::EncoderThread(VideoEncoder& encoder, size_t frame_bytes, int depth)
    : encoder_(encoder) {
  buffers_.resize(static_cast<size_t>(depth));
  for (size_t i = 0; i < buffers_.size(); ++i) {
    buffers_[i].resize(frame_bytes);
    free_.push_back(i);
  }
  thread_ = std::thread([this] { run(); });
}

EncoderThread::~EncoderThread() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
}

unsigned char* EncoderThread::acquire() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return !free_.empty() || error_; });
  if (error_) std::rethrow_exception(error_);
  current_ = free_.front();
  free_.pop_front();
  return buffers_[current_].data();
}

void EncoderThread::submit() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    drawn_.push_back(current_);
  }
  changed_.notify_all();
}

void EncoderThread::drain() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return (drawn_.empty() && !busy_) || error_; });
  if (error_) std::rethrow_exception(error_);
}

void EncoderThread::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    changed_.wait(lock, [this] { return !drawn_.empty() || stop_; });
    if (drawn_.empty()) return;  // stopped with nothing left
    const size_t i = drawn_.front();
    drawn_.pop_front();
    busy_ = true;
    lock.unlock();
    std::exception_ptr error;
    try {
      encoder_.add_frame(buffers_[i].data());
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    busy_ = false;
    free_.push_back(i);
    if (error) {
      error_ = error;
      changed_.notify_all();
      return;
    }
    changed_.notify_all();
  }
}

}  // namespace gymsim
