#pragma once
// Error kinds that front ends map to exit codes (README: 2 usage, 3 bad input, 4 device).
// Library code throws these for expected failures with a message that names the file,
// option or device feature; it never calls exit() or abort().
#include <stdexcept>
#include <string>

namespace vistf {

enum class ExitCode : int { ok = 0, failure = 1, usage = 2, bad_input = 3, device = 4 };

class Error : public std::runtime_error {
public:
    Error(ExitCode code, const std::string& what) : std::runtime_error(what), code_(code) {}
    ExitCode code() const noexcept { return code_; }

private:
    ExitCode code_;
};

/// A command-line option or parameter is missing, malformed or out of range (exit 2).
struct UsageError : Error {
    explicit UsageError(const std::string& what) : Error(ExitCode::usage, what) {}
};

/// An input file is unreadable, truncated, inconsistent or unsupported (exit 3).
struct InputError : Error {
    explicit InputError(const std::string& what) : Error(ExitCode::bad_input, what) {}
};

/// No usable Vulkan device, or the device cannot hold what was asked of it (exit 4).
struct DeviceError : Error {
    explicit DeviceError(const std::string& what) : Error(ExitCode::device, what) {}
};

}  // namespace vistf
