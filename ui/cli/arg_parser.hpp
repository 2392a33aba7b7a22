#pragma once
// A small command-line parser: options are looked up by name (--name VALUE or
// --name=VALUE), what remains are positionals; finish() rejects anything unrecognised.
// All failures are UsageErrors (exit 2) naming the option.
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace vistf::cli {

class ArgParser {
public:
    ArgParser(std::string command, std::vector<std::string> args);

    /// True if `--name` is present (consumed).
    bool flag(std::string_view name);
    /// Value of `--name`, if present (consumed). Throws when the value is missing.
    std::optional<std::string> value(std::string_view name);
    /// Every value of a repeatable option, in order.
    std::vector<std::string> values(std::string_view name);

    /// Every value after `--name` up to the next option (so `--images a.png b.png`), over all
    /// occurrences. Throws when an occurrence has no value.
    std::vector<std::string> list(std::string_view name);

    std::optional<double> number(std::string_view name, double lo, double hi);
    std::optional<long long> integer(std::string_view name, long long lo, long long hi);

    /// The remaining arguments that are not options; call after all lookups.
    std::vector<std::string> positionals();
    /// Throws UsageError for any option that was not looked up.
    void finish();

    const std::string& command() const { return command_; }

private:
    std::string command_;
    std::vector<std::string> args_;
    std::vector<bool> used_;
};

/// Throws UsageError naming `option` when `path`'s folder does not exist, so that a
/// command fails before its work, not after it.
void require_output_folder(const std::string& path, const std::string& option);
/// Throws UsageError when writing `output` would replace one of `inputs`.
void refuse_overwrite(const std::string& output, const std::vector<std::string>& inputs, const std::string& option);
/// An output a command will write: its option, its path if given, and the extensions it may
/// have (lower case, with the dot; empty: any).
struct OutputSpec {
    const char* option;
    std::optional<std::string> path;
    std::vector<std::string> extensions = {};
};
/// Before any work: each given output must name a file (not a folder) with one of its
/// extensions, in an existing, writable folder, and must not be one of the inputs.
void check_outputs(std::initializer_list<OutputSpec> outputs, const std::vector<std::string>& inputs);
/// Throws UsageError when `args` (a command's, as typed) give a --report that is the same
/// file as any other argument: an input, an output, the FILE of a FILE:NAME. main checks it
/// for every command, before any work.
void refuse_report_over_arguments(const std::vector<std::string>& args);
/// The UsageError of check_outputs for one path.
void check_output(const OutputSpec& output, const std::vector<std::string>& inputs = {});
/// `--exposure auto|G` (render, auto-tf): 0 for auto (the default), else the gain G in (0, 64].
double exposure_option(ArgParser& args);
/// `--name auto|X`: nullopt when absent or auto, else X, which must be a number inside
/// [lo, hi] (or (lo, hi] when `open_low`); the error reads "NAME must be auto or `what`".
std::optional<double> auto_or_number(ArgParser& args, std::string_view name, double lo, double hi, bool open_low, std::string_view what);
/// `count` integers in lo..hi joined by 'x' ("512x384"); `form` names them in the message ("WxH").
std::vector<std::int64_t> parse_extent(const std::string& text, std::size_t count, const std::string& option, std::int64_t lo, std::int64_t hi,
                                       const char* form);

}  // namespace vistf::cli
