#pragma once
// The TF tab's Export...: the output path (by default beside the volume), its checks, and
// what a finished export reported, as the panel, the status line and the frame log show it.
// No window here; the export itself runs as a TfExportJob (tf_export_job.hpp).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "compute/interop/tf_export.hpp"

namespace vistf::viewer {

/// `<the volume's folder>/<its stem>_<format><extension>`; in the current folder when that
/// folder cannot be written, and "vistf_tf_<format><extension>" there without a volume.
std::string default_export_path(const std::string& volume_path, TfExportFormat f);
/// `<the volume's folder>/<its stem><tail>` (ch2.nii.gz's stem is ch2; a DICOM folder's, its
/// name); in the current folder when that folder cannot be written, and `without_volume` +
/// `tail` there when no volume is open. Where the viewer's outputs go by default.
std::string beside_volume(const std::string& volume_path, const std::string& tail, const std::string& without_volume);

/// Throws UsageError naming `path` when it cannot be written as `f`: empty, a folder, in a
/// folder that does not exist, without the format's extension, or one of `inputs` (the
/// volume open, the TF file loaded), as the CLI refuses to write over its inputs.
void check_export_path(const std::filesystem::path& path, TfExportFormat f, const std::vector<std::string>& inputs = {});

/// What the Export... section edits.
struct TfExportSettings {
    int format = 3;            ///< index into kTfExportFormats (vtk keeps the most)
    std::string path;          ///< the main file
    bool path_edited = false;  ///< typed by hand: a new format or volume leaves it alone
    std::string path_made_for; ///< the volume and format the default path was made for
};
TfExportFormat format_of(const TfExportSettings& s);
/// Puts the default path for `volume_path` and the chosen format in place, unless the path
/// was typed by hand.
void refresh_default_path(TfExportSettings& s, const std::string& volume_path);

/// A finished export as shown: its result (without the files' texts) and the files written.
struct ExportReport {
    TfExportResult result;
    std::vector<std::string> written;
};
/// The report of `result` written with its main file at `out`.
ExportReport report_of(const TfExportResult& result, const std::filesystem::path& out);
/// The status line: the chosen format's loss, which keeps the most, the files.
std::string summary(const ExportReport& r);
/// For the frame log: the report tf export writes, and the files written.
nlohmann::json to_json(const ExportReport& r);

}  // namespace vistf::viewer
