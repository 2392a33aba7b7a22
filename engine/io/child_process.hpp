#pragma once
// A library that is not safe on malformed input, run in a child process. GDCM asserts (and
// so aborts) on some malformed DICOM files and allocates gigabytes for a lying length field;
// libhdf5 1.10.8 reads past its buffers on some HDF5 files (the fuzzer's finds). What vistf
// asks of such a library runs in a forked child whose private memory and CPU time are
// bounded and whose stderr is captured; the child sends its result back through a memfd
// (volume_wire.hpp for a volume), and its failures come back as InputError (or
// InvalidParameter) naming the input.
//
// The child touches nothing of the parent's but memory it was forked with: it reports
// progress on a pipe of its own, and the parent's thread hands those reports to the caller's
// Progress and watches it for cancellation. (A Progress the child called itself could take a
// mutex that another of the parent's threads held at the fork: the child would wait forever.)
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

#include "engine/util/progress.hpp"

namespace vistf::io {

/// Writes n bytes to fd, or ends the child (_exit(1)) when it cannot: for the child's side.
void write_all(int fd, const void* p, std::size_t n);
/// Reads n bytes from fd; false when it ends first.
bool read_all(int fd, void* p, std::size_t n);

/// Length-prefixed strings (at most 64 MiB) and 64-bit integers over the memfd (native
/// byte order: the same machine reads what it wrote). Writers are for the child's side.
void write_string(int fd, std::string_view s);
void write_u64(int fd, std::uint64_t v);
/// Throws InputError naming `name` when the data ends early or a length is absurd.
std::string read_string(int fd, const std::string& name);
std::uint64_t read_u64(int fd, const std::string& name);

/// The CPU time a child may use, in seconds (RLIMIT_CPU; all its threads together): ten
/// minutes, far beyond what decoding the largest series vistf reads takes, so that only a
/// library caught in a loop on a malformed file reaches it.
inline constexpr std::uint64_t kChildCpuSeconds = 600;

/// The private memory a child that decodes `input_bytes` of files may take beyond what it
/// holds at the fork: room for a strongly compressed input (64 times its size, plus
/// 256 MiB), never more than twice the volume limit (max_volume_bytes()). A lying length
/// field then makes the allocation fail in the child, which reports the input, instead of
/// touching gigabytes. For every decoder child (DICOM, MINC 2).
std::uint64_t child_memory_budget(std::uint64_t input_bytes);

/// What a child runs, and the words its failures are reported in. Every message starts
/// with "<name>: ".
struct ChildTask {
    std::string name;          ///< the input: a file, a folder, a series
    std::uint64_t budget = 0;  ///< bytes of private memory the child may take beyond what it holds at the fork
    /// Seconds of CPU time after which the child is stopped (SIGXCPU, then SIGKILL a second
    /// later): "<name>: <library> used more than <cpu_seconds> s of CPU time and was
    /// stopped<after_crash>". 0: no limit.
    std::uint64_t cpu_seconds = kChildCpuSeconds;
    /// What runs in the child, named when it crashes: "the DICOM decoder (GDCM)" makes
    /// "<name>: the DICOM decoder (GDCM) crashed with signal 6 (Aborted)<after_crash>".
    std::string library;
    std::string after_crash;  ///< "; a file in it is malformed"
    std::string failed;       ///< when the child fails without a message: "<name>: <failed>"
    /// When the child runs out of `budget`: "<name>: <work> needs more than <budget> of
    /// memory; <oom_cause>".
    std::string work;
    std::string oom_cause;
    std::string stage;            ///< names the work when the caller cancels it: "reading DICOM <name>"
    std::function<void()> setup;  ///< runs first in the child, when set: the library's own settings
};

/// At most this much of a child's stderr reaches `log` (its start, then a line that says how
/// much more there was).
inline constexpr std::size_t kMaxChildLogBytes = 1u << 20;

/// What runs in the child: writes its result to `out_fd` and reports to `progress`, the
/// child's own Progress (never capture the caller's: see the top of this file). Its reports
/// reach the caller's Progress in order; its cancelled() is always false, since the parent
/// ends the child when the caller cancels.
using ChildBody = std::function<void(int out_fd, const Progress& progress)>;

/// Runs `body(out_fd, child_progress)` in a forked child, its private memory limited to
/// `task.budget` more bytes, its CPU time to `task.cpu_seconds` and its stderr captured
/// (the first kMaxChildLogBytes handed to `log` when set, dropped otherwise). Meanwhile the
/// calling thread polls the child (every 100 ms at most): it hands the child's progress
/// reports to `progress`, and when `progress` is cancelled it kills the child (SIGKILL) and
/// throws Cancelled at once. Once the child has exited cleanly, `receive(in_fd)` reads what
/// it wrote, from the start. The child's InputError and InvalidParameter are thrown again
/// here (exit codes 3 and 2); its std::bad_alloc becomes an InputError ("needs more than
/// `budget`"), its crash or its running out of CPU time an InputError naming `task.name`
/// and the signal. An exception from `progress.report` kills the child and propagates.
void run_in_child(const ChildTask& task, const Progress& progress, const std::function<void(std::string_view)>& log, const ChildBody& body,
                  const std::function<void(int in_fd)>& receive);

}  // namespace vistf::io
