#include "engine/io/child_process.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <fcntl.h>
#include <poll.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "engine/io/payload.hpp"
#include "engine/util/errors.hpp"

namespace vistf::io {

void write_all(int fd, const void* p, std::size_t n) {
    const auto* b = static_cast<const char*>(p);
    while (n > 0) {
        const ssize_t w = ::write(fd, b, n);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) ::_exit(1);
        b += w;
        n -= static_cast<std::size_t>(w);
    }
}

bool read_all(int fd, void* p, std::size_t n) {
    auto* b = static_cast<char*>(p);
    while (n > 0) {
        const ssize_t r = ::read(fd, b, n);
        if (r < 0 && errno == EINTR) continue;
        if (r <= 0) return false;
        b += r;
        n -= static_cast<std::size_t>(r);
    }
    return true;
}

void write_u64(int fd, std::uint64_t v) { write_all(fd, &v, sizeof v); }

void write_string(int fd, std::string_view s) {
    write_u64(fd, s.size());
    write_all(fd, s.data(), s.size());
}

std::uint64_t read_u64(int fd, const std::string& name) {
    std::uint64_t v = 0;
    if (!read_all(fd, &v, sizeof v)) throw InputError(name + ": reading the result back from the child process failed (short result)");
    return v;
}

std::string read_string(int fd, const std::string& name) {
    const std::uint64_t n = read_u64(fd, name);
    if (n > (64u << 20)) throw InputError(name + ": reading the result back from the child process failed (bad length)");
    std::string s(n, '\0');
    if (!read_all(fd, s.data(), n)) throw InputError(name + ": reading the result back from the child process failed (short result)");
    return s;
}

std::uint64_t child_memory_budget(std::uint64_t input_bytes) {
    const std::uint64_t cap = 2 * static_cast<std::uint64_t>(max_volume_bytes());
    constexpr std::uint64_t base = 256ull << 20;
    if (input_bytes > (std::numeric_limits<std::uint64_t>::max() - base) / 64) return cap;
    return std::min(cap, 64 * input_bytes + base);
}

namespace {

// The child's exit codes; its message on the error pipe says the rest.
constexpr int kFailed = 1;            // message: "<name>: what went wrong", or none
constexpr int kInvalidParameter = 2;  // message: name, value and range, each ended by a NUL
constexpr int kInputError = 3;        // message: the InputError's text

// Limits the child's private memory to what it uses now plus `budget` (RLIMIT_DATA counts
// malloc's mmaps on Linux >= 4.7). Relative to the current size, so that a sanitizer's
// reserved shadow memory does not count against it.
void limit_memory(std::uint64_t budget) {
    std::uint64_t data_kb = 0;
    if (FILE* f = std::fopen("/proc/self/status", "r")) {
        char line[256];
        while (std::fgets(line, sizeof line, f))
            if (std::strncmp(line, "VmData:", 7) == 0) data_kb = std::strtoull(line + 7, nullptr, 10);
        std::fclose(f);
    }
    const rlimit lim{static_cast<rlim_t>(data_kb * 1024 + budget), static_cast<rlim_t>(data_kb * 1024 + budget)};
    ::setrlimit(RLIMIT_DATA, &lim);
}

// Ends the child after `seconds` of CPU time: SIGXCPU at the soft limit (its default action
// ends the process), SIGKILL at the hard one a second later should the library block it.
void limit_cpu(std::uint64_t seconds) {
    if (seconds == 0) return;
    const rlimit lim{static_cast<rlim_t>(seconds), static_cast<rlim_t>(seconds + 1)};
    ::setrlimit(RLIMIT_CPU, &lim);
}

// A stage name on the progress pipe is cut to this; a record (length, stage, fraction) then
// stays below PIPE_BUF and is written at once.
constexpr std::uint32_t kMaxStageBytes = 1024;

// The child's Progress: each report a record on the progress pipe, for the parent to hand
// on. It never cancels: the parent watches the caller's Progress and kills the child.
class PipeProgress final : public Progress {
public:
    explicit PipeProgress(int fd) : fd_(fd) {}
    void report(std::string_view stage, double fraction) const override {
        const auto n = static_cast<std::uint32_t>(std::min<std::size_t>(stage.size(), kMaxStageBytes));
        char record[sizeof n + kMaxStageBytes + sizeof fraction];
        std::memcpy(record, &n, sizeof n);
        std::memcpy(record + sizeof n, stage.data(), n);
        std::memcpy(record + sizeof n + n, &fraction, sizeof fraction);
        write_all(fd_, record, sizeof n + n + sizeof fraction);
    }
    bool cancelled() const override { return false; }

private:
    int fd_;
};

[[noreturn]] void child_main(const ChildTask& task, const ChildBody& body, int data_fd, int error_fd, int progress_fd) {
    // Die by the signal if the library aborts or faults: handlers inherited from the host (a
    // crash reporter, a sanitizer, libFuzzer) must not treat the child's crash as their own.
    for (int sig : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGXCPU}) std::signal(sig, SIG_DFL);
    sigset_t xcpu;
    sigemptyset(&xcpu);
    sigaddset(&xcpu, SIGXCPU);
    ::sigprocmask(SIG_UNBLOCK, &xcpu, nullptr);  // the forking thread's mask must not keep the CPU limit from ending it
    if (task.setup) task.setup();
    limit_memory(task.budget);
    limit_cpu(task.cpu_seconds);
    int code = kFailed;
    std::string message;
    try {
        const PipeProgress progress(progress_fd);
        body(data_fd, progress);
        ::_exit(0);
    } catch (const InputError& e) {
        code = kInputError;
        message = e.what();
    } catch (const InvalidParameter& e) {
        code = kInvalidParameter;
        for (const std::string* s : {&e.name(), &e.value(), &e.range()}) message += *s + '\0';
    } catch (const std::bad_alloc&) {
        code = kInputError;
        message = task.name + ": " + task.work + " needs more than " + format_bytes(static_cast<double>(task.budget)) + " of memory; " + task.oom_cause;
    } catch (const std::exception& e) {
        message = task.name + ": " + e.what();
    }
    write_all(error_fd, message.data(), message.size());
    ::_exit(code);
}

// The InvalidParameter whose name, value and range `message` holds (child_main's format).
[[noreturn]] void throw_invalid_parameter(const std::string& message, const std::string& name) {
    std::string part[3];
    std::size_t at = 0;
    for (std::string& p : part) {
        const std::size_t end = message.find('\0', at);
        if (end == std::string::npos) throw InputError(name + ": reading the result back from the child process failed (bad parameter)");
        p = message.substr(at, end - at);
        at = end + 1;
    }
    throw InvalidParameter(part[0], part[1], part[2]);
}

// A file descriptor, closed when it goes out of scope.
struct Fd {
    int fd = -1;
    explicit Fd(int f) : fd(f) {}
    Fd(const Fd&) = delete;
    Fd& operator=(const Fd&) = delete;
    ~Fd() { reset(); }
    void reset() {
        if (fd >= 0) ::close(fd);
        fd = -1;
    }
};

// The forked child. Killed (SIGKILL) and reaped when it goes out of scope unreaped (the
// caller cancelled, its Progress threw, poll failed): it never outlives run_in_child.
class Child {
public:
    explicit Child(pid_t pid) : pid_(pid) {}
    Child(const Child&) = delete;
    Child& operator=(const Child&) = delete;
    ~Child() { kill(); }
    // Reaps the child if it has ended (`flags` WNOHANG) or once it ends (0); true once reaped.
    bool reap(int flags) {
        while (!reaped_) {
            const pid_t r = ::wait4(pid_, &status_, flags, &usage_);
            if (r == pid_) reaped_ = true;
            else if (r == 0) return false;  // WNOHANG: still running
            else if (errno != EINTR) reaped_ = true;  // ECHILD: reaped for us (SIGCHLD ignored); status unknown, 0
        }
        return true;
    }
    void kill() {
        if (reaped_) return;
        ::kill(pid_, SIGKILL);
        reap(0);
    }
    int status() const { return status_; }
    double cpu_seconds() const {
        const auto s = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
        return s(usage_.ru_utime) + s(usage_.ru_stime);
    }

private:
    pid_t pid_;
    bool reaped_ = false;
    int status_ = 0;
    rusage usage_{};
};

// What one read of a non-blocking pipe found.
enum class Got { data, nothing, end };

// One read of `fd` (non-blocking) into `into`, of which at most `limit` bytes are kept.
Got read_once(int fd, std::string& into, std::size_t limit) {
    char buf[65536];
    for (;;) {
        const ssize_t r = ::read(fd, buf, sizeof buf);
        if (r > 0) {
            into.append(buf, std::min(static_cast<std::size_t>(r), limit - std::min(limit, into.size())));
            return Got::data;
        }
        if (r < 0 && errno == EINTR) continue;
        return r < 0 && (errno == EAGAIN || errno == EWOULDBLOCK) ? Got::nothing : Got::end;
    }
}

// Hands the complete progress records (PipeProgress's) in `pending` to `progress`, in order,
// and keeps the incomplete rest. False, the rest dropped, when a record makes no sense.
bool hand_on(std::string& pending, const Progress& progress) {
    std::size_t at = 0;
    for (std::uint32_t n = 0; pending.size() - at >= sizeof n; at += sizeof n + n + sizeof(double)) {
        std::memcpy(&n, pending.data() + at, sizeof n);
        if (n > kMaxStageBytes) {
            pending.clear();
            return false;
        }
        if (pending.size() - at < sizeof n + n + sizeof(double)) break;
        double fraction = 0;
        std::memcpy(&fraction, pending.data() + at + sizeof n + n, sizeof fraction);
        if (std::isfinite(fraction)) progress.report(std::string_view(pending.data() + at + sizeof n, n), std::clamp(fraction, 0.0, 1.0));
    }
    pending.erase(0, at);
    return true;
}

// The child's stderr (a memfd): its first kMaxChildLogBytes, then a line saying how much
// more there was. A library that prints without end costs the parent no more than that.
std::string read_log(int fd) {
    struct stat st {};
    if (::fstat(fd, &st) != 0 || st.st_size <= 0) return {};
    const auto size = static_cast<std::uint64_t>(st.st_size);
    std::string text(static_cast<std::size_t>(std::min<std::uint64_t>(size, kMaxChildLogBytes)), '\0');
    std::size_t got = 0;
    while (got < text.size()) {
        const ssize_t r = ::pread(fd, text.data() + got, text.size() - got, static_cast<off_t>(got));
        if (r < 0 && errno == EINTR) continue;
        if (r <= 0) break;
        got += static_cast<std::size_t>(r);
    }
    text.resize(got);
    if (size > got) text += "\n[" + format_bytes(static_cast<double>(size - got)) + " more of the decoder's output left out]\n";
    return text;
}

}  // namespace

void run_in_child(const ChildTask& task, const Progress& progress, const std::function<void(std::string_view)>& log, const ChildBody& body,
                  const std::function<void(int in_fd)>& receive) {
    const std::string& name = task.name;
    const Fd data{::memfd_create("vistf-child", MFD_CLOEXEC)};
    // The child's stderr: kept for `log`, or dropped.
    const Fd log_fd{log ? ::memfd_create("vistf-child-stderr", MFD_CLOEXEC) : ::open("/dev/null", O_WRONLY | O_CLOEXEC)};
    // The error pipe carries the child's message when it fails; the progress pipe its
    // reports. Both non-blocking on the parent's side, which polls them.
    int error_pipe[2] = {-1, -1}, progress_pipe[2] = {-1, -1};
    const bool piped = ::pipe2(error_pipe, O_CLOEXEC) == 0 && ::pipe2(progress_pipe, O_CLOEXEC) == 0;
    const int pipe_errno = errno;
    Fd error_in{error_pipe[0]}, error_out{error_pipe[1]}, progress_in{progress_pipe[0]}, progress_out{progress_pipe[1]};
    if (data.fd < 0 || log_fd.fd < 0 || !piped) throw InputError(name + ": cannot create a pipe (" + std::strerror(pipe_errno) + ")");
    for (int fd : {error_in.fd, progress_in.fd}) ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
    std::fflush(nullptr);
    const pid_t pid = ::fork();
    if (pid < 0) throw InputError(name + ": cannot fork (" + std::strerror(errno) + ")");
    if (pid == 0) {
        ::dup2(log_fd.fd, STDERR_FILENO);  // the library's own text: shown by the caller's choice, not on the terminal
        child_main(task, body, data.fd, error_out.fd, progress_out.fd);  // reports through its own PipeProgress
    }
    error_out.reset();  // the child holds the write ends alone: they end when it does
    progress_out.reset();
    Child child(pid);

    // Until the child has ended: hand its reports on, on this thread, and stop it when the
    // caller cancels. Each wait is at most 100 ms, so a cancel takes effect within that.
    // The loop ends on the child's end, not on the pipes': whatever else holds them.
    constexpr std::size_t kMaxMessageBytes = 1u << 20;
    std::string message, records;
    bool error_open = true, progress_open = true, garbled = false;
    const auto take_progress = [&] {
        const Got got = read_once(progress_in.fd, records, std::numeric_limits<std::size_t>::max());
        if (got == Got::end) progress_open = false;
        if (garbled) records.clear();  // still read, so that the child never blocks on a full pipe
        else garbled = !hand_on(records, progress);
        return got == Got::data;
    };
    const auto take_message = [&] {
        const Got got = read_once(error_in.fd, message, kMaxMessageBytes);
        if (got == Got::end) error_open = false;
        return got == Got::data;
    };
    while (!child.reap(WNOHANG)) {
        if (progress.cancelled()) {
            child.kill();
            throw Cancelled("cancelled during " + task.stage + "; nothing was written");
        }
        pollfd fds[2] = {{error_open ? error_in.fd : -1, POLLIN, 0}, {progress_open ? progress_in.fd : -1, POLLIN, 0}};
        // Both pipes at their end: the child is exiting; look again soon.
        const int ready = ::poll(fds, 2, error_open || progress_open ? 100 : 2);
        if (ready < 0 && errno != EINTR) throw InputError(name + ": cannot watch the child process (" + std::strerror(errno) + ")");
        if (fds[1].revents) take_progress();
        if (fds[0].revents) take_message();
    }
    // What it wrote last is still in the pipes.
    while (progress_open && take_progress()) {}
    while (error_open && take_message()) {}

    if (log) {
        const std::string text = read_log(log_fd.fd);
        if (!text.empty()) log(text);
    }
    progress.throw_if_cancelled(task.stage);
    const int status = child.status();
    if (WIFSIGNALED(status)) {
        const int sig = WTERMSIG(status);
        if (sig == SIGXCPU || (sig == SIGKILL && task.cpu_seconds > 0 && child.cpu_seconds() >= static_cast<double>(task.cpu_seconds)))
            throw InputError(name + ": " + task.library + " used more than " + std::to_string(task.cpu_seconds) + " s of CPU time and was stopped" +
                             task.after_crash);
        throw InputError(name + ": " + task.library + " crashed with signal " + std::to_string(sig) + " (" + strsignal(sig) + ")" + task.after_crash);
    }
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        if (WIFEXITED(status) && WEXITSTATUS(status) == kInputError) throw InputError(message);
        if (WIFEXITED(status) && WEXITSTATUS(status) == kInvalidParameter) throw_invalid_parameter(message, name);
        throw InputError(message.empty() ? name + ": " + task.failed : message);
    }
    ::lseek(data.fd, 0, SEEK_SET);
    receive(data.fd);
}

}  // namespace vistf::io
