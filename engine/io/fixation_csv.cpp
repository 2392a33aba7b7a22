#include "engine/io/fixation_csv.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "engine/io/bytes.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"

namespace vistf::io {

namespace {

std::vector<std::string_view> cells(std::string_view line) {
    std::vector<std::string_view> out;
    std::size_t pos = 0;
    while (true) {
        const auto comma = line.find(',', pos);
        out.push_back(text::trim(line.substr(pos, comma == std::string_view::npos ? std::string_view::npos : comma - pos)));
        if (comma == std::string_view::npos) return out;
        pos = comma + 1;
    }
}

}  // namespace

GazeRecording parse_fixation_csv(std::string_view t, const std::string& name, bool zero_based) {
    if (t.find('\0') != std::string_view::npos) throw InputError(name + ": not a CSV fixation list (binary data)");
    GazeRecording rec;
    rec.source = name;
    rec.coordinate_base = zero_based ? 0 : 1;
    std::map<std::string, int> column;
    std::map<std::pair<std::string, std::string>, int> trial_of;
    text::for_each_content_line(t, [&](std::size_t line_no, std::string_view line) {
        const auto row = cells(line);
        const std::string where = name + ": line " + std::to_string(line_no);
        if (column.empty()) {
            std::vector<std::string> names;
            for (auto c : row) names.push_back(text::lower(c));
            for (const char* required : {"image", "subject", "x", "y"})
                if (std::find(names.begin(), names.end(), required) == names.end())
                    throw InputError(where + ": header has no \"" + required + "\" column (expected image,subject,x,y[,duration_ms])");
            for (std::size_t i = 0; i < names.size(); ++i)
                if (!column.emplace(names[i], static_cast<int>(i)).second) throw InputError(where + ": header names column \"" + names[i].substr(0, 24) + "\" twice");
            rec.eyes_recorded = column.count("eye") > 0;
            return;
        }
        if (row.size() != column.size()) throw InputError(where + ": " + std::to_string(row.size()) + " fields, the header has " + std::to_string(column.size()));
        auto field = [&](const char* key) { return row[static_cast<std::size_t>(column.at(key))]; };
        auto number = [&](const char* key) {
            const auto v = text::parse_double(field(key));
            if (!v || !std::isfinite(*v)) throw InputError(where + ": " + key + " \"" + std::string(field(key).substr(0, 24)) + "\" is not a finite number");
            return *v;
        };
        GazeFixation f;
        f.x = number("x");
        f.y = number("y");
        if (column.count("duration_ms")) f.duration_ms = number("duration_ms");
        else if (column.count("duration")) f.duration_ms = number("duration");
        if (f.duration_ms < 0) throw InputError(where + ": negative fixation duration");
        if (column.count("eye")) {
            const auto e = text::lower(field("eye"));
            if (e == "l" || e == "left") f.eye = 'L';
            else if (e == "r" || e == "right") f.eye = 'R';
            else throw InputError(where + ": eye \"" + e.substr(0, 8) + "\" is not L or R");
        }
        const std::string image(field("image")), subject(field("subject"));
        if (image.empty() || subject.empty()) throw InputError(where + ": empty image or subject");
        const auto key = std::make_pair(image, subject);
        auto it = trial_of.find(key);
        if (it == trial_of.end()) {
            it = trial_of.emplace(key, static_cast<int>(rec.trials.size())).first;
            rec.trials.push_back({image + "/" + subject, subject, image, line_no});
        }
        f.trial = it->second;
        rec.fixations.push_back(f);
    });
    if (column.empty()) throw InputError(name + ": empty fixation list (no header row)");
    return rec;
}

GazeRecording read_fixation_csv(const std::filesystem::path& path, bool zero_based) {
    const Bytes b = read_file(path);
    return parse_fixation_csv(as_text(b), path.string(), zero_based);
}

}  // namespace vistf::io
