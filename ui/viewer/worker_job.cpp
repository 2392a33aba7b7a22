#include "ui/viewer/worker_job.hpp"

namespace vistf::viewer {

struct WorkerJob::Watch : Progress {
    WorkerJob& job;
    explicit Watch(WorkerJob& j) : job(j) {}
    void report(std::string_view stage, double fraction) const override {
        std::lock_guard lock(job.mutex_);
        job.stage_ = stage;
        job.fraction_ = fraction;
    }
    bool cancelled() const override { return job.cancel_; }
};

WorkerJob::WorkerJob(std::function<void(const Progress&)> work)
    : thread_([this, w = std::move(work)] {
          try {
              const Watch watch(*this);
              w(watch);
          } catch (const Cancelled&) {
              std::lock_guard lock(mutex_);
              error_ = "cancelled";
          } catch (const std::exception& e) {
              std::lock_guard lock(mutex_);
              error_ = e.what();
          }
          finished_ = true;
      }) {}

WorkerJob::~WorkerJob() { stop(); }

void WorkerJob::stop() {
    cancel_ = true;
    if (thread_.joinable()) thread_.join();
}

std::pair<std::string, double> WorkerJob::progress() const {
    std::lock_guard lock(mutex_);
    return {stage_, fraction_};
}

std::string WorkerJob::error() const {
    std::lock_guard lock(mutex_);
    return error_;
}

}  // namespace vistf::viewer
