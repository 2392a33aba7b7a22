#pragma once
// The viewer's background work, one type for every kind (auto TF and its comparison, rules,
// cluster edits, TF export, attention, clustering): Job<Result, Request> runs on a worker thread
// (WorkerJob) over an immutable snapshot it was given, reports progress, can be cancelled,
// and keeps its result with the owner it was started for. The window thread takes a result
// only while that owner is still what is open (take_result_for), so a stale one is dropped,
// never shown or saved over another's file.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ui/viewer/worker_job.hpp"

namespace vistf::viewer {

/// What a job's result belongs to: the counts of the volumes opened, TFs set and clustering
/// sessions opened when it started. A job sets the parts it reads; the others never make it
/// stale.
struct JobOwner {
    std::optional<std::uint64_t> volume, tf, session;

    /// nullopt when `now` still has every part this owner set; else what changed, for the status.
    std::optional<std::string> stale_against(const JobOwner& now) const {
        if (volume && volume != now.volume) return "another volume was opened while it ran";
        if (session && session != now.session) return "another clustering session was opened while it ran";
        if (tf && tf != now.tf) return "the TF was changed while it ran";
        return std::nullopt;
    }
};

/// Numbers the work posts as it goes (auto TF: D_JS of each Newton evaluation), for the panel.
class JobLog {
public:
    void post(double v) {
        std::lock_guard lock(mutex_);
        values_.push_back(v);
    }
    std::vector<double> values() const {
        std::lock_guard lock(mutex_);
        return values_;
    }

private:
    mutable std::mutex mutex_;
    std::vector<double> values_;
};

/// What the window needs of any job: to show it, cancel it, and stop it at close.
class AnyJob {
public:
    virtual ~AnyJob() = default;
    /// Unique over the run: which job this is, for logs (an address may be reused).
    std::uint64_t id() const { return id_; }
    virtual const std::string& what() const = 0;  ///< "auto TF", "rules", ...: for messages
    virtual void cancel() = 0;
    virtual void stop() = 0;  ///< cancels and waits; error() then tells how it ended
    virtual bool finished() const = 0;
    virtual std::pair<std::string, double> progress() const = 0;
    virtual std::string error() const = 0;  ///< once finished: "", "cancelled", or what it threw

private:
    static std::uint64_t next_id() {
        static std::atomic<std::uint64_t> n{0};
        return ++n;
    }
    const std::uint64_t id_ = next_id();
};

struct NoRequest {};

/// `work(progress, log)` on a worker thread, started at once. `request`: what it was asked to
/// do, kept for the window (an export's file and format); `owner`: what it belongs to.
template <class Result, class Request = NoRequest>
class Job final : public AnyJob {
public:
    using Work = std::function<Result(const Progress&, JobLog&)>;

    Job(std::string what, JobOwner owner, Work work, Request request = {})
        : what_(std::move(what)), owner_(std::move(owner)), request_(std::move(request)),
          work_([this, w = std::move(work)](const Progress& progress) {
              Result r = w(progress, log_);
              std::lock_guard lock(mutex_);
              result_ = std::move(r);
          }) {}

    const std::string& what() const override { return what_; }
    void cancel() override { work_.cancel(); }
    void stop() override { work_.stop(); }
    bool finished() const override { return work_.finished(); }
    std::pair<std::string, double> progress() const override { return work_.progress(); }
    std::string error() const override { return work_.error(); }
    std::vector<double> log() const { return log_.values(); }
    const JobOwner& owner() const { return owner_; }
    const Request& request() const { return request_; }

    /// Once finished without error: the result, once.
    std::optional<Result> take_result() {
        std::lock_guard lock(mutex_);
        return std::exchange(result_, std::nullopt);
    }
    /// The result only while the job's owner is still `now`; otherwise it is dropped and
    /// `stale` says why.
    std::optional<Result> take_result_for(const JobOwner& now, std::optional<std::string>& stale) {
        stale = owner_.stale_against(now);
        std::optional<Result> r = take_result();
        if (stale) r.reset();
        return r;
    }

private:
    const std::string what_;
    const JobOwner owner_;
    const Request request_;
    JobLog log_;
    std::mutex mutex_;
    std::optional<Result> result_;
    WorkerJob work_;  // last: started once the rest exists, stopped (cancelled, joined) first
};

/// A job as the panel shows it: a copy taken each frame, so that panel code never holds a job
/// the window may destroy.
struct JobStatus {
    bool running = false;
    std::string stage;
    double fraction = 0;
};

inline JobStatus status_of(const AnyJob* job) {
    if (!job || job->finished()) return {};
    const auto [stage, fraction] = job->progress();
    return {true, stage, fraction};
}

}  // namespace vistf::viewer
