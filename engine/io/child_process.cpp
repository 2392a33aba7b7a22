#include "engine/io/child_process.hpp"

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/resource.h>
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

[[noreturn]] void child_main(const ChildTask& task, const std::function<void(int)>& body, int data_fd, int error_fd) {
    // Die by the signal if the library aborts or faults: handlers inherited from the host (a
    // crash reporter, a sanitizer, libFuzzer) must not treat the child's crash as their own.
    for (int sig : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL}) std::signal(sig, SIG_DFL);
    if (task.setup) task.setup();
    limit_memory(task.budget);
    int code = kFailed;
    std::string message;
    try {
        body(data_fd);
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

}  // namespace

void run_in_child(const ChildTask& task, const Progress& progress, const std::function<void(std::string_view)>& log,
                  const std::function<void(int out_fd)>& body, const std::function<void(int in_fd)>& receive) {
    const std::string& name = task.name;
    const int data_fd = ::memfd_create("vistf-child", MFD_CLOEXEC);
    // The child's stderr: kept for `log`, or dropped.
    const int log_fd = log ? ::memfd_create("vistf-child-stderr", MFD_CLOEXEC) : ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    struct FdCloser {
        int fd;
        ~FdCloser() {
            if (fd >= 0) ::close(fd);
        }
    } close_data{data_fd}, close_log{log_fd};
    int error_pipe[2];
    if (data_fd < 0 || log_fd < 0 || ::pipe(error_pipe) != 0) throw InputError(name + ": cannot create a pipe (" + std::strerror(errno) + ")");
    std::fflush(nullptr);
    const pid_t pid = ::fork();
    if (pid < 0) {
        ::close(error_pipe[0]);
        ::close(error_pipe[1]);
        throw InputError(name + ": cannot fork (" + std::strerror(errno) + ")");
    }
    if (pid == 0) {
        ::close(error_pipe[0]);
        ::dup2(log_fd, STDERR_FILENO);  // the library's own text: shown by the caller's choice, not on the terminal
        child_main(task, body, data_fd, error_pipe[1]);  // reports through its copy of progress
    }
    ::close(error_pipe[1]);
    std::string message;
    char buf[4096];
    for (ssize_t r; (r = ::read(error_pipe[0], buf, sizeof buf)) != 0;) {
        if (r < 0 && errno == EINTR) continue;
        if (r < 0) break;
        message.append(buf, static_cast<std::size_t>(r));
    }
    ::close(error_pipe[0]);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
    if (log) {
        std::string text;
        ::lseek(log_fd, 0, SEEK_SET);
        for (ssize_t r; (r = ::read(log_fd, buf, sizeof buf)) > 0;) text.append(buf, static_cast<std::size_t>(r));
        if (!text.empty()) log(text);
    }
    progress.throw_if_cancelled(task.stage);  // an interrupt reaches the child too
    if (WIFSIGNALED(status))
        throw InputError(name + ": " + task.library + " crashed with signal " + std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) + ")" +
                         task.after_crash);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        if (WIFEXITED(status) && WEXITSTATUS(status) == kInputError) throw InputError(message);
        if (WIFEXITED(status) && WEXITSTATUS(status) == kInvalidParameter) throw_invalid_parameter(message, name);
        throw InputError(message.empty() ? name + ": " + task.failed : message);
    }
    ::lseek(data_fd, 0, SEEK_SET);
    receive(data_fd);
}

}  // namespace vistf::io
