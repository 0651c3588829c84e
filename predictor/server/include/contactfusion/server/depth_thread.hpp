#pragma once
/// @file
/// The server's depth thread: images are prepared off the fusion thread, one at a time in
/// order (PredictionService::depth_preparer()), and handed back to be committed on it, so an
/// image's milliseconds never delay the 1 kHz F/T cycles.

#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include "contactfusion/prediction/depth_preparer.hpp"
#include "contactfusion/scene/kinematics.hpp"

namespace contactfusion::server {

// A depth image's expensive half, computed on the depth thread (DepthPreparer).
struct DepthJob {
  std::shared_ptr<const generators::DepthImage> image;
  scene::KinematicsData kinematics;  // where the image entered the stream
  predictor::PreparedDepth prepared;
};

/// Prepares DepthJobs in order on its own thread; `done` is called (from it) after each.
class DepthThread {
 public:
  // At most this many images wait: a camera faster than the work gets images dropped.
  static constexpr std::size_t kMaxQueued = 2;
  DepthThread(predictor::DepthPreparer* preparer, std::function<void()> done) : preparer_(preparer), done_(std::move(done)) {
    thread_ = std::thread([this] { Loop(); });
  }
  ~DepthThread() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  bool Busy() {
    std::lock_guard<std::mutex> lock(mutex_);
    return queued_.size() >= kMaxQueued;
  }
  void Push(DepthJob job) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      queued_.push_back(std::move(job));
      ++in_flight_;
    }
    wake_.notify_all();
  }
  // The prepared jobs, oldest first.
  void TakeDone(std::deque<DepthJob>* out) {
    std::lock_guard<std::mutex> lock(mutex_);
    while (!done_jobs_.empty()) {
      out->push_back(std::move(done_jobs_.front()));
      done_jobs_.pop_front();
      --in_flight_;
    }
  }
  bool Idle() {
    std::lock_guard<std::mutex> lock(mutex_);
    return in_flight_ == 0;
  }

 private:
  void Loop() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_.wait(lock, [&] { return stop_ || !queued_.empty(); });
      if (queued_.empty()) return;  // stopping, nothing left
      DepthJob job = std::move(queued_.front());
      queued_.pop_front();
      lock.unlock();
      preparer_->Prepare(*job.image, job.kinematics, &job.prepared);
      lock.lock();
      done_jobs_.push_back(std::move(job));
      lock.unlock();
      done_();
      lock.lock();
    }
  }
  predictor::DepthPreparer* preparer_;
  std::function<void()> done_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<DepthJob> queued_, done_jobs_;
  std::size_t in_flight_{0};
  bool stop_{false};
  std::thread thread_;
};


}  // namespace contactfusion::server
