#pragma once
// The thread under every viewer Job (jobs.hpp): library work on a worker thread, so the window
// stays live. The panel reads the stage and fraction the work reports and can cancel it. The
// work must not touch what the window thread changes meanwhile: Job gives it a snapshot.
#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "engine/util/progress.hpp"

namespace vistf::viewer {

class WorkerJob {
public:
    /// Starts `work` at once; it reports to, and polls cancellation from, the Progress given.
    explicit WorkerJob(std::function<void(const Progress&)> work);
    /// Cancels and waits.
    ~WorkerJob();
    WorkerJob(const WorkerJob&) = delete;
    WorkerJob& operator=(const WorkerJob&) = delete;

    void cancel() { cancel_ = true; }
    /// Cancels and waits for the work to end; error() then tells how it ended.
    void stop();
    bool finished() const { return finished_; }
    std::pair<std::string, double> progress() const;
    /// Once finished: empty when the work returned, "cancelled" after cancel(), else what it threw.
    std::string error() const;

private:
    struct Watch;
    mutable std::mutex mutex_;
    std::string stage_ = "starting", error_;
    double fraction_ = 0;
    std::atomic<bool> cancel_{false}, finished_{false};
    std::thread thread_;  // last: started once the rest exists
};


}  // namespace vistf::viewer
