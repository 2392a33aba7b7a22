#include "ui/viewer/tf_export_view.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <iterator>

#include "engine/util/errors.hpp"

namespace vistf::viewer {

namespace fs = std::filesystem;

std::string default_export_path(const std::string& volume_path, TfExportFormat f) {
    return beside_volume(volume_path, std::string("_") + name_of(f) + file_extension_of(f), "vistf_tf");
}

std::string beside_volume(const std::string& volume_path, const std::string& tail, const std::string& without_volume) {
    if (volume_path.empty()) return without_volume + tail;
    fs::path volume(volume_path);
    if (volume.filename().empty()) volume = volume.parent_path();  // a DICOM folder given as "dir/"
    std::string stem = volume.filename().string();
    if (stem.ends_with(".gz")) stem.resize(stem.size() - 3);  // ch2.nii.gz -> ch2
    stem = fs::path(stem).stem().string();
    const fs::path folder = volume.parent_path();
    // Beside the volume when its folder takes files (../shared's data may be read-only).
    const bool writable = ::access(folder.empty() ? "." : folder.c_str(), W_OK) == 0;
    return ((writable ? folder : fs::path()) / (stem + tail)).string();
}

void check_export_path(const fs::path& path, TfExportFormat f, const std::vector<std::string>& inputs) {
    const std::string ext = file_extension_of(f);
    if (path.empty()) throw UsageError("give the file to export to (" + ext + ")");
    const std::string name = path.filename().string();
    if (!name.ends_with(ext) || name.size() == ext.size()) throw UsageError(path.string() + ": " + name_of(f) + " writes a " + ext + " file");
    std::error_code ec;
    const fs::path folder = path.parent_path().empty() ? fs::path(".") : path.parent_path();
    if (!fs::is_directory(folder, ec)) throw UsageError(path.string() + ": the folder " + folder.string() + " does not exist");
    if (fs::is_directory(path, ec)) throw UsageError(path.string() + " is a folder");
    if (::access(folder.c_str(), W_OK) != 0) throw UsageError(path.string() + ": the folder " + folder.string() + " is not writable");
    std::vector<fs::path> outputs{path};
    if (const char* script = script_suffix_of(f)) outputs.push_back(exported_path(path, {script, ""}));
    for (const auto& o : outputs) {
        if (fs::is_directory(o, ec)) throw UsageError(o.string() + " is a folder");
        for (const auto& input : inputs)
            if (!input.empty() && fs::equivalent(o, input, ec))
                throw UsageError(o.string() + " is read by the viewer (the volume or the TF file): export elsewhere");
    }
}

TfExportFormat format_of(const TfExportSettings& s) {
    constexpr int n = static_cast<int>(std::size(kTfExportFormats));
    return kTfExportFormats[std::clamp(s.format, 0, n - 1)];
}

void refresh_default_path(TfExportSettings& s, const std::string& volume_path) {
    if (s.path_edited) return;
    const std::string made_for = volume_path + '\n' + name_of(format_of(s));
    if (made_for == s.path_made_for) return;  // the folder's access is checked once, not every frame
    s.path = default_export_path(volume_path, format_of(s));
    s.path_made_for = made_for;
}

ExportReport report_of(const TfExportResult& result, const fs::path& out) {
    ExportReport r{result, {}};
    for (const auto& f : result.files) r.written.push_back(exported_path(out, f).string());
    r.result.files.clear();  // written; the panel keeps only what it shows
    return r;
}

std::string summary(const ExportReport& r) {
    char msg[256];
    const TfExportResult& x = r.result;
    std::snprintf(msg, sizeof msg, "exported %s: opacity L2 %.3f, D_JS %.4f (the TF itself %.4f); %s keeps the most", name_of(x.format), x.loss().opacity_l2,
                  x.loss().js_divergence, x.js_divergence_original, name_of(x.keeps_most));
    std::string s = msg;
    for (std::size_t i = 0; i < r.written.size(); ++i) s += (i ? ", " : "; wrote ") + r.written[i];
    return s;
}

nlohmann::json to_json(const ExportReport& r) {
    nlohmann::json j = vistf::to_json(r.result);  // the report tf export writes, below ui/
    j["outputs"] = r.written;
    return j;
}

}  // namespace vistf::viewer
