#pragma once
// Frame images written off the render thread: a bounded queue drained by
// writer threads, so PNG/EXR encoding overlaps rendering. submit() blocks
// while the queue is full (bounded memory); finish() waits for every write
// and rethrows the first failure.
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <filesystem>
#include <mutex>
#include <thread>
#include <vector>

#include "io/image.h"

namespace locshade::io {

class ImageQueue {
 public:
  // threads >= 1 writers; capacity >= 1 frames waiting (each one frame's pixels).
  ImageQueue(unsigned threads, std::size_t capacity);
  ~ImageQueue();
  ImageQueue(const ImageQueue&) = delete;
  ImageQueue& operator=(const ImageQueue&) = delete;

  struct Job {
    std::filesystem::path path;
    std::uint32_t width = 0;
    std::uint32_t height = 0;
    bool isFloat = false;
    std::vector<std::uint8_t> pixels;
    double* writeMs = nullptr;  // where to store the write time (must outlive finish())
  };
  void submit(Job job);
  void finish();

 private:
  void run();
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Job> jobs_;
  std::size_t capacity_;
  std::size_t busy_ = 0;
  bool stopping_ = false;
  std::exception_ptr failure_;
  std::vector<std::thread> threads_;
};

}  // namespace locshade::io
