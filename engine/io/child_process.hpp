#pragma once
// A library that is not safe on malformed input, run in a child process. GDCM asserts (and
// so aborts) on some malformed DICOM files and allocates gigabytes for a lying length field;
// libhdf5 1.10.8 reads past its buffers on some HDF5 files (the fuzzer's finds). What vistf
// asks of such a library runs in a forked child whose private memory is bounded and whose
// stderr is captured; the child sends its result back through a memfd, and its failures
// come back as InputError (or InvalidParameter) naming the input.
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

/// What a child runs, and the words its failures are reported in. Every message starts
/// with "<name>: ".
struct ChildTask {
    std::string name;          ///< the input: a file, a folder, a series
    std::uint64_t budget = 0;  ///< bytes of private memory the child may take beyond what it holds at the fork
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

/// Runs `body(out_fd)` in a forked child, its private memory limited to `task.budget` more
/// bytes and its stderr captured (handed to `log` when set, dropped otherwise). Once the
/// child has exited cleanly, `receive(in_fd)` reads what it wrote, from the start.
/// The child's InputError and InvalidParameter are thrown again here (exit codes 3 and 2);
/// its std::bad_alloc becomes an InputError ("needs more than `budget`"), its crash an
/// InputError naming `task.name` and the signal; cancellation of `progress` (which reaches
/// the child too, on an interrupt) throws Cancelled.
void run_in_child(const ChildTask& task, const Progress& progress, const std::function<void(std::string_view)>& log,
                  const std::function<void(int out_fd)>& body, const std::function<void(int in_fd)>& receive);

}  // namespace vistf::io
