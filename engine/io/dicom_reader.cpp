// DICOM series via GDCM: one folder (or one file), a single SeriesInstanceUID, slices
// sorted by their Image Position (Patient) projected on the slice normal, and each
// slice's Modality LUT (rescale slope/intercept) applied.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>

#include <gdcmImageReader.h>
#include <gdcmScanner.h>
#include <gdcmTag.h>

#include "engine/io/payload.hpp"
#include "engine/io/readers.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/progress.hpp"
#include "engine/util/text.hpp"

namespace vistf::io {

namespace {

const gdcm::Tag kSeriesUid(0x0020, 0x000e), kPosition(0x0020, 0x0032), kOrientation(0x0020, 0x0037);

std::optional<std::vector<double>> parse_ds(const char* v, std::size_t n) {
    if (!v) return std::nullopt;
    std::string s(v);
    std::replace(s.begin(), s.end(), '\\', ' ');
    return text::parse_doubles(s, n);
}

std::optional<ScalarType> gdcm_type(const gdcm::PixelFormat& pf) {
    switch (pf.GetScalarType()) {
        case gdcm::PixelFormat::UINT8: return ScalarType::u8;
        case gdcm::PixelFormat::INT8: return ScalarType::i8;
        case gdcm::PixelFormat::UINT16: return ScalarType::u16;
        case gdcm::PixelFormat::INT16: return ScalarType::i16;
        case gdcm::PixelFormat::UINT32: return ScalarType::u32;
        case gdcm::PixelFormat::INT32: return ScalarType::i32;
        case gdcm::PixelFormat::FLOAT32: return ScalarType::f32;
        case gdcm::PixelFormat::FLOAT64: return ScalarType::f64;
        default: return std::nullopt;
    }
}

struct Slice {
    std::string file;
    double position = 0;  ///< along the slice normal, mm
};

}  // namespace

Volume read_dicom(const std::filesystem::path& folder_or_file) {
    const std::string name = folder_or_file.string();
    std::vector<std::string> files;
    std::error_code ec;
    if (std::filesystem::is_directory(folder_or_file, ec)) {
        for (const auto& e : std::filesystem::directory_iterator(folder_or_file, ec))
            if (e.is_regular_file() && e.path().filename().string()[0] != '.') files.push_back(e.path().string());
        std::sort(files.begin(), files.end());
    } else if (std::filesystem::is_regular_file(folder_or_file, ec)) {
        files.push_back(name);
    }
    if (files.empty()) throw InputError(name + ": no files to read as DICOM");

    gdcm::Scanner scanner;
    scanner.AddTag(kSeriesUid);
    scanner.AddTag(kPosition);
    scanner.AddTag(kOrientation);
    if (!scanner.Scan(files)) throw InputError(name + ": GDCM could not scan the folder");
    std::vector<std::string> dicom;
    for (const auto& f : files)
        if (scanner.IsKey(f.c_str())) dicom.push_back(f);
    if (dicom.empty()) throw InputError(name + ": no DICOM files found");

    const auto series = scanner.GetValues(kSeriesUid);
    if (series.size() > 1) {
        std::string list;
        for (const auto& s : series) list += (list.empty() ? "" : ", ") + s;
        throw InputError(name + ": folder mixes " + std::to_string(series.size()) + " DICOM series (" + list +
                         "); give a folder holding one series");
    }

    // Sort along the normal of the first slice's orientation (row x column cosines).
    std::vector<Slice> slices;
    std::optional<std::vector<double>> iop = parse_ds(scanner.GetValue(dicom[0].c_str(), kOrientation), 6);
    std::array<double, 3> normal{0, 0, 1};
    if (iop) {
        const auto& o = *iop;
        normal = {o[1] * o[5] - o[2] * o[4], o[2] * o[3] - o[0] * o[5], o[0] * o[4] - o[1] * o[3]};
    }
    bool have_positions = true;
    for (const auto& f : dicom) {
        const auto ipp = parse_ds(scanner.GetValue(f.c_str(), kPosition), 3);
        if (!ipp) have_positions = false;
        slices.push_back({f, ipp ? (*ipp)[0] * normal[0] + (*ipp)[1] * normal[1] + (*ipp)[2] * normal[2] : 0.0});
    }
    std::vector<std::string> warnings;
    if (slices.size() > 1 && !have_positions) {
        warnings.push_back(name + ": some slices have no Image Position (Patient); ordered by file name");
    } else {
        std::stable_sort(slices.begin(), slices.end(), [](const Slice& a, const Slice& b) { return a.position < b.position; });
        for (std::size_t i = 1; i < slices.size(); ++i)
            if (std::fabs(slices[i].position - slices[i - 1].position) < 1e-6)
                throw InputError(name + ": two slices at the same position (" + slices[i - 1].file + ", " + slices[i].file + ")");
    }

    VolumeHeader vh;
    vh.format = "dicom";
    Bytes payload;
    std::vector<std::pair<double, double>> rescale;  // per slice (slope, intercept)
    std::size_t slice_bytes = 0;
    std::int64_t frames_per_file = 1;
    Progress progress("reading DICOM " + name, static_cast<double>(slices.size()));
    for (std::size_t i = 0; i < slices.size(); ++i) {
        gdcm::ImageReader reader;
        reader.SetFileName(slices[i].file.c_str());
        if (!reader.Read()) throw InputError(slices[i].file + ": GDCM cannot read this file as an image");
        const gdcm::Image& img = reader.GetImage();
        const auto type = gdcm_type(img.GetPixelFormat());
        if (!type) throw InputError(slices[i].file + ": unsupported pixel format " + std::string(img.GetPixelFormat().GetScalarTypeAsString()));
        if (img.GetPixelFormat().GetSamplesPerPixel() != 1)
            throw InputError(slices[i].file + ": " + std::to_string(img.GetPixelFormat().GetSamplesPerPixel()) + " samples per pixel; only greyscale is supported");
        const std::int64_t cols = img.GetDimension(0), rows = img.GetDimension(1);
        const std::int64_t frames = img.GetNumberOfDimensions() > 2 ? img.GetDimension(2) : 1;
        if (i == 0) {
            vh.type = *type;
            vh.dims = {cols, rows, frames * static_cast<std::int64_t>(slices.size())};
            frames_per_file = frames;
            vh.spacing = {img.GetSpacing(0), img.GetSpacing(1), frames > 1 ? img.GetSpacing(2) : 1.0};
            slice_bytes = static_cast<std::size_t>(cols * rows * frames) * scalar_size(vh.type);
            payload.reserve(checked_payload_bytes(vh, name));
        } else if (*type != vh.type || cols != vh.dims[0] || rows != vh.dims[1] || frames != frames_per_file) {
            throw InputError(slices[i].file + ": " + std::to_string(cols) + " x " + std::to_string(rows) + " " + std::string(scalar_name(*type)) +
                             " differs from the first slice (" + std::to_string(vh.dims[0]) + " x " + std::to_string(vh.dims[1]) + " " +
                             std::string(scalar_name(vh.type)) + ")");
        }
        if (img.GetBufferLength() != slice_bytes) throw InputError(slices[i].file + ": pixel data length does not match its dimensions");
        const std::size_t at = payload.size();
        payload.resize(at + slice_bytes);
        if (!img.GetBuffer(reinterpret_cast<char*>(payload.data() + at))) throw InputError(slices[i].file + ": cannot decode pixel data");
        rescale.emplace_back(img.GetSlope(), img.GetIntercept());
        progress.update(static_cast<double>(i + 1));
    }
    if (slices.size() > 1) {
        // Slice spacing from positions: the median step, and a warning if steps vary.
        std::vector<double> steps;
        for (std::size_t i = 1; i < slices.size(); ++i) steps.push_back(slices[i].position - slices[i - 1].position);
        std::vector<double> sorted = steps;
        std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
        const double median = sorted[sorted.size() / 2];
        if (have_positions) vh.spacing[2] = median;
        for (double s : steps)
            if (std::fabs(s - median) > 1e-3 * std::max(1.0, median)) {
                warnings.push_back(name + ": slice spacing varies (" + std::to_string(s) + " vs " + std::to_string(median) + " mm); using the median");
                break;
            }
    }
    vh.warnings = warnings;

    const bool uniform = std::all_of(rescale.begin(), rescale.end(), [&](const auto& r) { return r == rescale[0]; });
    if (uniform) {
        vh.slope = rescale[0].first;
        vh.intercept = rescale[0].second;
        return make_volume(std::move(vh), std::move(payload), name);
    }
    // Per-slice rescale (common in PET): convert each slice to f32 with its own LUT.
    Volume raw = make_volume(vh, std::move(payload), name);
    Bytes out(raw.voxel_count() * sizeof(float));
    float* o = reinterpret_cast<float*>(out.data());
    const std::size_t per_slice = raw.voxel_count() / rescale.size();
    for (std::size_t i = 0; i < raw.voxel_count(); ++i) {
        const auto& [slope, inter] = rescale[i / per_slice];
        o[i] = static_cast<float>(raw.value(i) * slope + inter);
    }
    raw.type = ScalarType::f32;
    raw.data = std::move(out);
    return raw;
}

}  // namespace vistf::io
