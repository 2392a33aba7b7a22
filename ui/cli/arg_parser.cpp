#include "ui/cli/arg_parser.hpp"

#include <unistd.h>

#include <algorithm>

#include <cstdlib>

#include <cstdio>
#include <filesystem>

#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"

namespace vistf::cli {

ArgParser::ArgParser(std::string command, std::vector<std::string> args)
    : command_(std::move(command)), args_(std::move(args)), used_(args_.size(), false) {}

bool ArgParser::flag(std::string_view name) {
    bool found = false;
    for (std::size_t i = 0; i < args_.size(); ++i)
        if (!used_[i] && args_[i] == name) used_[i] = found = true;
    return found;
}

std::vector<std::string> ArgParser::values(std::string_view name) {
    std::vector<std::string> out;
    const std::string eq = std::string(name) + "=";
    for (std::size_t i = 0; i < args_.size(); ++i) {
        if (used_[i]) continue;
        if (args_[i] == name) {
            if (i + 1 >= args_.size())
                throw UsageError(std::string(name) + " needs a value (see vistf " + command_ + " --help)");
            used_[i] = used_[i + 1] = true;
            out.push_back(args_[i + 1]);
            ++i;
        } else if (args_[i].rfind(eq, 0) == 0) {
            used_[i] = true;
            out.push_back(args_[i].substr(eq.size()));
        }
    }
    return out;
}

std::optional<std::string> ArgParser::value(std::string_view name) {
    const auto v = values(name);
    if (v.size() > 1) throw UsageError(std::string(name) + " given " + std::to_string(v.size()) + " times");
    return v.empty() ? std::nullopt : std::optional(v[0]);
}

std::optional<double> ArgParser::number(std::string_view name, double lo, double hi) {
    const auto v = value(name);
    if (!v) return std::nullopt;
    const auto d = text::parse_double(*v);
    if (!d || !(*d >= lo && *d <= hi))
    {
        char range[96];
        std::snprintf(range, sizeof range, "[%g, %g]", lo, hi);
        throw UsageError(std::string(name) + " must be a number in " + range + ", got \"" + *v + "\"");
    }
    return d;
}

std::optional<long long> ArgParser::integer(std::string_view name, long long lo, long long hi) {
    const auto v = value(name);
    if (!v) return std::nullopt;
    const auto d = text::parse_int(*v);
    if (!d || *d < lo || *d > hi)
        throw UsageError(std::string(name) + " must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got \"" + *v + "\"");
    return d;
}

std::vector<std::string> ArgParser::list(std::string_view name) {
    std::vector<std::string> out;
    for (std::size_t i = 0; i < args_.size(); ++i) {
        if (used_[i] || args_[i] != name) continue;
        used_[i] = true;
        std::size_t k = i + 1;
        for (; k < args_.size() && !used_[k] && !(args_[k].size() > 1 && args_[k][0] == '-'); ++k) {
            used_[k] = true;
            out.push_back(args_[k]);
        }
        if (k == i + 1) throw UsageError(std::string(name) + " needs at least one value (see vistf " + command_ + " --help)");
        i = k - 1;
    }
    return out;
}

std::vector<std::string> ArgParser::positionals() {
    std::vector<std::string> out;
    for (std::size_t i = 0; i < args_.size(); ++i)
        if (!used_[i] && (args_[i].size() < 2 || args_[i][0] != '-' || args_[i] == "-")) {
            used_[i] = true;
            out.push_back(args_[i]);
        }
    return out;
}

void ArgParser::finish() {
    for (std::size_t i = 0; i < args_.size(); ++i)
        if (!used_[i]) throw UsageError("unknown option or extra argument \"" + args_[i] + "\" (see vistf " + command_ + " --help)");
}

void require_output_folder(const std::string& path, const std::string& option) {
    const std::filesystem::path p(path);
    std::error_code ec;
    if (p.has_parent_path() && !std::filesystem::is_directory(p.parent_path(), ec))
        throw UsageError(option + ": folder " + p.parent_path().string() + " does not exist");
}

void refuse_overwrite(const std::string& output, const std::vector<std::string>& inputs, const std::string& option) {
    std::error_code ec;
    for (const auto& in : inputs)
        if (!in.empty() && std::filesystem::exists(output, ec) && std::filesystem::equivalent(output, in, ec))
            throw UsageError(option + " " + output + " would overwrite the input " + in);
}

void check_output(const OutputSpec& o, const std::vector<std::string>& inputs) {
    if (!o.path) return;
    const std::string option = o.option;
    const std::filesystem::path p(*o.path);
    std::error_code ec;
    if (p.filename().empty() || std::filesystem::is_directory(p, ec))
        throw UsageError(option + " must name a file, but " + *o.path + " is a folder");
    if (!o.extensions.empty()) {
        // Multi-part extensions (".nii.gz") match the name's end.
        const std::string name = text::lower(p.filename().string());
        if (std::none_of(o.extensions.begin(), o.extensions.end(), [&](const std::string& e) { return name.size() > e.size() && name.ends_with(e); })) {
            std::string known;
            for (const auto& e : o.extensions) known += (known.empty() ? "" : " or ") + e;
            throw UsageError(option + " " + *o.path + " must end in " + known + " (the format written there)");
        }
    }
    require_output_folder(*o.path, option);
    const std::filesystem::path folder = p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
    if (::access(folder.c_str(), W_OK) != 0) throw UsageError(option + ": folder " + folder.string() + " is not writable");
    refuse_overwrite(*o.path, inputs, option);
}

void check_outputs(std::initializer_list<OutputSpec> outputs, const std::vector<std::string>& inputs) {
    for (const auto& o : outputs) check_output(o, inputs);
}

namespace {
bool same_file(const std::filesystem::path& a, const std::filesystem::path& b) {
    std::error_code ec1, ec2;
    const auto ca = std::filesystem::weakly_canonical(a, ec1), cb = std::filesystem::weakly_canonical(b, ec2);
    return !ec1 && !ec2 && ca == cb;
}
}  // namespace

void refuse_report_over_arguments(const std::vector<std::string>& args) {
    std::optional<std::string> report;
    for (std::size_t k = 0; k < args.size(); ++k) {
        if (args[k] == "--report" && k + 1 < args.size()) report = args[k + 1];
        else if (args[k].starts_with("--report=")) report = args[k].substr(9);
    }
    if (!report) return;
    for (std::size_t k = 0; k < args.size(); ++k) {
        std::string a = args[k];
        if (a == "--report" || a.starts_with("--report=")) {
            if (a == "--report") ++k;
            continue;
        }
        if (const auto eq = a.find('='); a.starts_with("--") && eq != std::string::npos) a = a.substr(eq + 1);
        if (a.empty() || a[0] == '-') continue;
        // FILE:NAME (a preset in a file) names FILE.
        const auto colon = a.rfind(':');
        for (const std::string& named : {a, colon != std::string::npos && colon > 0 ? a.substr(0, colon) : std::string()})
            if (!named.empty() && same_file(*report, named))
                throw UsageError("--report " + *report + " would write over " + named + ", which the command line names (an input or an output)");
    }
}

std::vector<std::int64_t> parse_extent(const std::string& text, std::size_t count, const std::string& option, std::int64_t lo, std::int64_t hi,
                                       const char* form) {
    const auto parts = text::split(text, "x");
    std::vector<std::int64_t> out;
    for (const auto part : parts) {
        const auto v = text::parse_int(part);
        if (!v || *v < lo || *v > hi) break;
        out.push_back(*v);
    }
    if (parts.size() != count || out.size() != count)
        throw UsageError(option + " must be " + form + " with each in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got \"" + text + "\"");
    return out;
}

std::optional<double> auto_or_number(ArgParser& args, std::string_view name, double lo, double hi, bool open_low, std::string_view what) {
    const auto v = args.value(name);
    if (!v || *v == "auto") return std::nullopt;
    char* end = nullptr;
    const double x = std::strtod(v->c_str(), &end);
    if (end == v->c_str() || *end != '\0' || !((open_low ? x > lo : x >= lo) && x <= hi))
        throw UsageError(std::string(name) + " must be auto or " + std::string(what) + ", got \"" + *v + "\"");
    return x;
}

double exposure_option(ArgParser& args) { return auto_or_number(args, "--exposure", 0, 64, true, "a gain in (0, 64]").value_or(0); }

}  // namespace vistf::cli
