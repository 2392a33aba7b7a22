#include "engine/io/eyelink_asc.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <optional>
#include <set>

#include "engine/io/bytes.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"

namespace vistf::io {

namespace {

constexpr std::size_t kMaxAscBytes = std::size_t{1} << 31;  // 2 GiB of text: far beyond any recording
constexpr std::size_t kMaxWarningsKept = 50;                 // all are counted, the first few kept verbatim

// Keywords edf2asc writes whose lines carry nothing we need.
const std::set<std::string, std::less<>> kSkippedKeywords = {
    "SFIX", "SSACC", "ESACC", "SBLINK", "EBLINK", "INPUT", "BUTTON", "SAMPLES", "EVENTS", "PRESCALER",
    "VPRESCALER", "PUPIL", "FLAGS", "RES", "BLINK", "SAMPLE", "PRECISION"};

class AscParser {
public:
    AscParser(std::string_view text, std::string name, const AscOptions& options) : text_(text), name_(std::move(name)), options_(options) {
        rec_.source = name_;
        rec_.coordinate_base = 0;
    }

    GazeRecording parse() {
        if (text_.find('\0') != std::string_view::npos) throw InputError(name_ + ": not an EyeLink ASC file (binary data; convert .edf files with edf2asc)");
        std::size_t pos = 0;
        while (pos < text_.size()) {
            auto end = text_.find('\n', pos);
            if (end == std::string_view::npos) end = text_.size();
            ++line_no_;
            line(text_.substr(pos, end - pos));
            pos = end + 1;
        }
        if (!saw_asc_line_) throw InputError(name_ + ": not an EyeLink ASC file (no START, END, MSG or EFIX lines)");
        if (open_) warn("trial \"" + rec_.trials.back().id + "\" (line " + std::to_string(rec_.trials.back().line) + ") has no END; its fixations are kept");
        finish_screen();
        const auto dropped = warnings_ > kMaxWarningsKept ? warnings_ - kMaxWarningsKept : 0;
        if (dropped) rec_.warnings.push_back(std::to_string(dropped) + " more warnings not listed");
        return std::move(rec_);
    }

private:
    [[noreturn]] void fail(const std::string& what) const { throw InputError(name_ + ": line " + std::to_string(line_no_) + ": " + what); }

    void warn(const std::string& what) {
        if (++warnings_ <= kMaxWarningsKept) rec_.warnings.push_back(name_ + ": line " + std::to_string(line_no_) + ": " + what);
    }

    double number(std::string_view token, const char* field) const {
        const auto v = text::parse_double(token);
        if (!v) fail(std::string(field) + " \"" + std::string(token.substr(0, 24)) + "\" is not a number");
        return *v;
    }

    void line(std::string_view raw) {
        if (!raw.empty() && raw.back() == '\r') raw.remove_suffix(1);
        if (raw.empty()) return;
        // Header comments, calibration banners and continuation lines of calibration
        // messages (they start with whitespace), and sample lines (they start with a time).
        const char c = raw.front();
        if (c == '*' || c == '>' || c == ';' || c == ' ' || c == '\t' || std::isdigit(static_cast<unsigned char>(c))) return;
        const auto tokens = text::split(raw, " \t");
        if (tokens.empty()) return;
        const std::string_view key = tokens[0];
        if (key == "MSG") return message(raw, tokens);
        if (key == "START") return start(tokens);
        if (key == "END") return end(tokens);
        if (key == "EFIX") return fixation(tokens);
        if (kSkippedKeywords.count(key)) { saw_asc_line_ = true; return; }
        const bool word = std::all_of(key.begin(), key.end(), [](char ch) { return std::isupper(static_cast<unsigned char>(ch)) || ch == '_'; });
        if (!word) fail("\"" + std::string(key.substr(0, 24)) + "\" is neither an ASC keyword nor a sample line (is this an EyeLink ASC file?)");
        warn("unknown event type \"" + std::string(key) + "\" skipped");
    }

    void message(std::string_view raw, const std::vector<std::string_view>& tokens) {
        saw_asc_line_ = true;
        if (tokens.size() < 2) fail("MSG without a time stamp");
        number(tokens[1], "MSG time");
        // The message text follows the time stamp, optionally after a signed integer offset
        // (edf2asc writes "MSG <time> <offset> text" for messages sent with a delay).
        std::size_t k = 2;
        if (tokens.size() > 3 && text::parse_int(tokens[2])) k = 3;
        if (k >= tokens.size()) return;
        const std::string_view msg = text::trim(raw.substr(static_cast<std::size_t>(tokens[k].data() - raw.data())));
        if (tokens[k] == "DISPLAY_COORDS" || tokens[k] == "GAZE_COORDS") {
            if (tokens.size() < k + 5) fail(std::string(tokens[k]) + " needs four numbers");
            double b[4];
            for (int i = 0; i < 4; ++i) b[i] = number(tokens[k + 1 + static_cast<std::size_t>(i)], tokens[k] == "DISPLAY_COORDS" ? "DISPLAY_COORDS" : "GAZE_COORDS");
            auto& target = tokens[k] == "DISPLAY_COORDS" ? display_ : gaze_;
            target = std::array<double, 4>{b[0], b[1], b[2], b[3]};
        } else if (tokens[k] == "TRIALID") {
            pending_id_ = std::string(text::trim(msg.substr(7)));
        }
        std::string stimulus;
        if (!options_.stimulus_msg.empty() && pending_stimulus_.empty() && match_stimulus_pattern(options_.stimulus_msg, msg, stimulus)) {
            pending_stimulus_ = stimulus;
            if (open_ && rec_.trials.back().stimulus.empty()) rec_.trials.back().stimulus = stimulus;
        }
    }

    void start(const std::vector<std::string_view>& tokens) {
        saw_asc_line_ = true;
        if (tokens.size() < 2) fail("START without a time stamp");
        number(tokens[1], "START time");
        if (open_) warn("trial \"" + rec_.trials.back().id + "\" (line " + std::to_string(rec_.trials.back().line) + ") has no END before the next START");
        GazeTrial t;
        t.id = pending_id_.empty() ? std::to_string(rec_.trials.size() + 1) : pending_id_;
        t.subject = options_.subject;
        t.stimulus = pending_stimulus_;
        t.line = line_no_;
        rec_.trials.push_back(std::move(t));
        open_ = true;
    }

    void end(const std::vector<std::string_view>& tokens) {
        saw_asc_line_ = true;
        if (tokens.size() < 2) fail("END without a time stamp");
        number(tokens[1], "END time");
        if (!open_) warn("END without START");
        open_ = false;
        pending_id_.clear();
        pending_stimulus_.clear();
    }

    void fixation(const std::vector<std::string_view>& tokens) {
        saw_asc_line_ = true;
        // EFIX <eye> <start> <end> <duration> <x> <y> <pupil> [<xres> <yres>]
        if (tokens.size() < 8) fail("EFIX needs eye, start, end, duration, x, y and pupil (" + std::to_string(tokens.size() - 1) + " fields)");
        if (tokens[1] != "L" && tokens[1] != "R") fail("EFIX eye \"" + std::string(tokens[1].substr(0, 8)) + "\" is not L or R");
        const double t0 = number(tokens[2], "EFIX start time"), t1 = number(tokens[3], "EFIX end time");
        const double duration = number(tokens[4], "EFIX duration");
        if (t1 < t0 || duration < 0) fail("EFIX ends before it starts");
        if (tokens[5] == "." || tokens[6] == ".") return warn("fixation without a position (tracking lost) skipped");
        GazeFixation f;
        f.eye = tokens[1][0];
        f.x = number(tokens[5], "EFIX x");
        f.y = number(tokens[6], "EFIX y");
        f.duration_ms = duration;
        if (!open_) return warn("fixation outside a START/END block skipped");
        f.trial = static_cast<int>(rec_.trials.size()) - 1;
        rec_.fixations.push_back(f);
    }

    void finish_screen() {
        if (display_) {
            rec_.screen_width = static_cast<int>(std::lround((*display_)[2] - (*display_)[0])) + 1;
            rec_.screen_height = static_cast<int>(std::lround((*display_)[3] - (*display_)[1])) + 1;
        } else if (gaze_) {
            // Inclusive bounds give even sizes on every real display; an odd size means the
            // recorder wrote an exclusive bound.
            auto size = [](double lo, double hi) {
                const int n = static_cast<int>(std::lround(hi - lo)) + 1;
                return n % 2 ? n - 1 : n;
            };
            rec_.screen_width = size((*gaze_)[0], (*gaze_)[2]);
            rec_.screen_height = size((*gaze_)[1], (*gaze_)[3]);
        }
        if (rec_.screen_width < 0 || rec_.screen_height < 0 || rec_.screen_width > 100000 || rec_.screen_height > 100000)
            throw InputError(name_ + ": screen size " + std::to_string(rec_.screen_width) + " x " + std::to_string(rec_.screen_height) + " from DISPLAY_COORDS is absurd");
    }

    std::string_view text_;
    std::string name_;
    const AscOptions& options_;
    GazeRecording rec_;
    std::size_t line_no_ = 0, warnings_ = 0;
    bool open_ = false, saw_asc_line_ = false;
    std::string pending_id_, pending_stimulus_;
    std::optional<std::array<double, 4>> display_, gaze_;
};

}  // namespace

bool match_stimulus_pattern(std::string_view pattern, std::string_view message, std::string& captured) {
    message = text::trim(message);
    const auto hole = pattern.find("%s");
    if (hole == std::string_view::npos) {
        if (message != text::trim(pattern)) return false;
        captured = std::string(message);
        return true;
    }
    const std::string_view prefix = pattern.substr(0, hole), suffix = pattern.substr(hole + 2);
    if (message.size() < prefix.size() + suffix.size() || message.substr(0, prefix.size()) != prefix) return false;
    const std::string_view rest = message.substr(prefix.size());
    const auto end = suffix.empty() ? rest.size() : rest.find(suffix);
    if (end == std::string_view::npos) return false;
    captured = std::string(text::trim(rest.substr(0, end)));
    return !captured.empty();
}

GazeRecording parse_eyelink_asc(std::string_view text, const std::string& name, const AscOptions& options) {
    return AscParser(text, name, options).parse();
}

GazeRecording read_eyelink_asc(const std::filesystem::path& path, const AscOptions& options) { return eyelink_from_bytes(read_file(path), path, options); }

GazeRecording eyelink_from_bytes(Bytes bytes, const std::filesystem::path& path, const AscOptions& options) {
    const std::string name = path.string();
    if (is_gzip(bytes)) bytes = inflate(bytes, kMaxAscBytes, name, /*allow_short=*/true);
    AscOptions opts = options;
    if (opts.subject.empty()) {
        std::string stem = path.filename().string();
        for (const char* ext : {".gz", ".asc", ".ASC"})
            if (stem.size() > std::strlen(ext) && stem.ends_with(ext)) stem.resize(stem.size() - std::strlen(ext));
        opts.subject = stem;
    }
    return parse_eyelink_asc(as_text(bytes), name, opts);
}

}  // namespace vistf::io
