#pragma once
// Error kinds that front ends map to exit codes (README: 2 usage, 3 bad input, 4 device,
// 130 cancelled).
// Library code throws these for expected failures with a message that names the file,
// option or device feature; it never calls exit() or abort().
#include <stdexcept>
#include <sstream>
#include <string>
#include <type_traits>

namespace vistf {

enum class ExitCode : int { ok = 0, failure = 1, usage = 2, bad_input = 3, device = 4, cancelled = 130 };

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

/// A parameter of a library call is out of its range (exit 2). Library code names the
/// parameter as the command line's option does, without dashes ("views", "newton-step"), or,
/// for an argument that is no option, in words with a space ("the map"); each front end
/// words it its own way (the CLI says "--views must be in 1..1000, got 0").
class InvalidParameter : public Error {
public:
    InvalidParameter(std::string name, std::string value, std::string range)
        : Error(ExitCode::usage, name + " must be in " + range + ", got " + value),
          name_(std::move(name)), value_(std::move(value)), range_(std::move(range)) {}
    template <class T>
        requires std::is_arithmetic_v<T>
    InvalidParameter(std::string name, T value, std::string range) : InvalidParameter(std::move(name), format(value), std::move(range)) {}
    const std::string& name() const noexcept { return name_; }
    const std::string& value() const noexcept { return value_; }
    const std::string& range() const noexcept { return range_; }

private:
    template <class T>
    static std::string format(T v) {
        std::ostringstream s;
        s << v;
        return s.str();
    }
    std::string name_, value_, range_;
};

/// Words that name options in braces as the command line does, without dashes:
/// "{stimulus-msg}", "{volume=}", "{all-images=True}", spelled for the command line
/// ("--stimulus-msg", "--volume", "--all-images") or for Python's keywords ("stimulus_msg",
/// "volume=", "all_images=True": what follows '=' is Python's alone). "{no-x|x=False}" names an
/// option whose Python form differs: --no-x, x=False. "{{" is a brace.
inline std::string spell_options(const std::string& words, bool python) {
    std::string out;
    for (std::size_t i = 0; i < words.size(); ++i) {
        if (words[i] == '{' && i + 1 < words.size() && words[i + 1] == '{') {
            out += '{';
            ++i;
            continue;
        }
        const std::size_t end = words[i] == '{' ? words.find('}', i) : std::string::npos;
        if (end == std::string::npos) {
            out += words[i];
            continue;
        }
        std::string option = words.substr(i + 1, end - i - 1);
        // {cli|python}: an option whose Python keyword has another form altogether.
        if (const std::size_t bar = option.find('|'); bar != std::string::npos) {
            out += python ? option.substr(bar + 1) : "--" + option.substr(0, bar);
            i = end;
            continue;
        }
        const std::size_t eq = option.find('=');
        std::string name = option.substr(0, eq);
        if (python) {
            for (char& c : name)
                if (c == '-') c = '_';
            out += name + (eq == std::string::npos ? "" : option.substr(eq));
        } else {
            out += "--" + name;
        }
        i = end;
    }
    return out;
}
/// `text` (a file or stimulus name) as it reads in such words: its braces doubled.
inline std::string literal_in_option_words(const std::string& text) {
    std::string out;
    for (const char c : text) out += c == '{' ? std::string("{{") : std::string(1, c);
    return out;
}

/// An input file is unreadable, truncated, inconsistent or unsupported (exit 3).
struct InputError : Error {
    explicit InputError(const std::string& what) : Error(ExitCode::bad_input, what) {}
};

/// An error of kind `Base` in words that name options (spell_options): what() is the command
/// line's spelling, python_words() Python's.
template <class Base>
class WithOptionWords : public Base {
public:
    explicit WithOptionWords(const std::string& words) : Base(spell_options(words, false)), words_(words) {}
    std::string python_words() const { return spell_options(words_, true); }

private:
    std::string words_;
};
/// The caller must choose differently (exit 2).
using OptionError = WithOptionWords<UsageError>;
/// An input to check, naming the options that choose it (exit 3).
using OptionInputError = WithOptionWords<InputError>;

/// An output cannot be written: no such folder, no permission, a full disk (exit 1). Nothing
/// is left half written (atomic_file.hpp).
struct OutputError : Error {
    explicit OutputError(const std::string& what) : Error(ExitCode::failure, what) {}
};

/// No usable Vulkan device, or the device cannot hold what was asked of it (exit 4).
struct DeviceError : Error {
    explicit DeviceError(const std::string& what) : Error(ExitCode::device, what) {}
};

}  // namespace vistf
