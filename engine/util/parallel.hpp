#pragma once
// The host's one thread pool: a worker per hardware thread for the C++ references and the
// volume preparation, which split their work statically (rows, slabs) and need no queue.
#include <algorithm>
#include <cstddef>
#include <thread>
#include <vector>

namespace vistf {

/// Workers on_each_worker uses: one per hardware thread, at most `max_threads` (0: no cap).
inline unsigned worker_count(unsigned max_threads = 0) {
    const unsigned n = std::max(1u, std::thread::hardware_concurrency());
    return max_threads ? std::min(n, max_threads) : n;
}

/// Calls f(worker, workers) on `workers` threads and joins them; each worker picks its share
/// (e.g. rows worker, worker + workers, ...).
template <class F>
void on_each_worker(unsigned workers, F&& f) {
    std::vector<std::thread> pool;
    pool.reserve(workers);
    for (unsigned w = 0; w < workers; ++w) pool.emplace_back([&f, w, workers] { f(w, workers); });
    for (auto& t : pool) t.join();
}

/// Calls f(begin, end) on contiguous shares of [0, n), one per worker.
template <class F>
void parallel_ranges(std::size_t n, F&& f, unsigned max_threads = 0) {
    on_each_worker(worker_count(max_threads), [&](unsigned w, unsigned workers) {
        const std::size_t b = n * w / workers, e = n * (w + 1) / workers;
        if (b < e) f(b, e);
    });
}

}  // namespace vistf
