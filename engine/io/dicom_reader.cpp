// DICOM series via GDCM: one folder (or one file), a single SeriesInstanceUID, slices
// sorted by their Image Position (Patient) projected on the slice normal, and each
// slice's Modality LUT (rescale slope/intercept) applied. Slices without a position all
// sit at the origin and are reported as duplicates rather than silently misordered.
#include <algorithm>
#include <functional>
#include <array>
#include <tuple>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>

#include <cstdio>
#include <cstring>

#include <gdcmDataSet.h>
#include <gdcmAttribute.h>
#include <gdcmImageReader.h>
#include <gdcmWriter.h>
#include <gdcmScanner.h>
#include <gdcmTag.h>

#include "engine/io/gdcm_child.hpp"
#include "engine/io/payload.hpp"
#include "engine/io/readers.hpp"
#include "engine/io/volume_wire.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/progress.hpp"
#include "engine/util/text.hpp"
#include "engine/volume/patient_axes.hpp"

namespace vistf::io {

namespace {

// The median of `steps` (non-empty), with a note when a step differs from it: the spacing of
// slices or dose frames read from their positions. The note names the step furthest from the
// median (`between(i)`: the ends of step i), since distances across it are wrong in a grid
// built at the median: a gap in a series, or slices that overlap.
double median_step(const std::vector<double>& steps, const std::string& what, std::vector<std::string>& notes,
                   const std::function<std::string(std::size_t)>& between) {
    std::vector<double> sorted = steps;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
    const double median = sorted[sorted.size() / 2];
    std::size_t worst = 0;
    for (std::size_t i = 1; i < steps.size(); ++i)
        if (std::fabs(steps[i] - median) > std::fabs(steps[worst] - median)) worst = i;
    if (std::fabs(steps[worst] - median) > 1e-3 * std::max(1.0, median)) {
        char msg[160];
        std::snprintf(msg, sizeof msg, " varies: %.4g mm between %s, where the median step is %.4g mm", steps[worst], between(worst).c_str(), median);
        notes.push_back(what + msg + "; the volume is built at the median, so distances across that step are wrong");
    }
    return median;
}

const gdcm::Tag kSeriesUid(0x0020, 0x000e);
const gdcm::Tag kModality(0x0008, 0x0060);
const gdcm::Tag kImageOrientation(0x0020, 0x0037);
// The order of the slices that share a position (a 4-D series: time points, phases).
const gdcm::Tag kTemporalPosition(0x0020, 0x0100), kAcquisitionNumber(0x0020, 0x0012), kInstanceNumber(0x0020, 0x0013);
// RT dose: a multi-frame grid whose frames lie at the Grid Frame Offset Vector's positions.
const gdcm::Tag kSopClass(0x0008, 0x0016), kNumberOfFrames(0x0028, 0x0008), kGridFrameOffsets(0x3004, 0x000c);
constexpr const char* kRtDoseStorage = "1.2.840.10008.5.1.4.1.1.481.2";

// GDCM's spacing of an RT dose (ImageHelper::GetSpacingValue, its Grid Frame Offset Vector
// branch) reads Number of Frames unconditionally: in a single-frame dose, which need not have
// it, gdcm::Attribute::SetFromDataElement is handed the empty element GetDataElement returns
// for a missing tag and its assertion aborts. Such a file is read from a copy in memory with
// Number of Frames = 1 added; the file itself is what the 1-frame dose says it is.
void open_image(gdcm::ImageReader& reader, const std::string& file, bool add_number_of_frames, std::stringstream& copy) {
    if (!add_number_of_frames) {
        reader.SetFileName(file.c_str());
        return;
    }
    gdcm::Reader raw;
    raw.SetFileName(file.c_str());
    if (!raw.Read()) throw InputError(file + ": GDCM cannot read this file as DICOM");
    const gdcm::Attribute<0x0028, 0x0008> one{1};
    raw.GetFile().GetDataSet().Replace(one.GetAsDataElement());
    gdcm::Writer writer;
    writer.SetStream(copy);
    writer.SetFile(raw.GetFile());
    writer.CheckFileMetaInformationOff();  // a copy, not a new file: its header stays as it was
    if (!writer.Write()) throw InputError(file + ": GDCM cannot re-encode this single-frame RT dose");
    reader.SetStream(copy);
}

// The frame positions of an RT dose along the slice normal (mm, relative to the first frame's
// Image Position): the Grid Frame Offset Vector, one value per frame. Empty when absent.
std::vector<double> grid_frame_offsets(const char* value, const std::string& file) {
    std::vector<double> offsets;
    if (!value) return offsets;
    for (const auto& item : text::split(std::string_view(value), "\\")) {
        const auto v = text::parse_double(text::trim(item));
        if (!v || !std::isfinite(*v)) throw InputError(file + ": Grid Frame Offset Vector (3004,000C) holds \"" + std::string(item) + "\", not a number");
        offsets.push_back(*v);
    }
    return offsets;
}

// GDCM reads a file whose uncompressed Pixel Data ends early ("Incomplete Pixel Data") and
// fills the rest with zeros. The (7FE0,0010) element whose length field holds `length` (the
// last such header in the file; pixel values that happen to look like the tag will not carry
// that length) must fit in the file: explicit VR (OB/OW) puts the value 12 bytes after the
// tag, implicit VR 8. Throws InputError; a header it cannot find is left to GDCM.
void require_complete_pixel_data(const std::string& file, std::uint32_t length) {
    std::FILE* f = std::fopen(file.c_str(), "rb");
    if (!f) throw InputError(file + ": cannot open");
    std::vector<unsigned char> bytes;
    unsigned char buf[65536];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) bytes.insert(bytes.end(), buf, buf + n);
    std::fclose(f);
    static constexpr unsigned char kTag[4] = {0xE0, 0x7F, 0x10, 0x00};
    for (std::size_t at = bytes.size() >= 4 ? bytes.size() - 4 : 0; at-- > 0;) {
        if (std::memcmp(bytes.data() + at, kTag, 4) != 0) continue;
        const bool explicit_vr = at + 12 <= bytes.size() && bytes[at + 4] == 'O' && (bytes[at + 5] == 'B' || bytes[at + 5] == 'W');
        const std::size_t start = at + (explicit_vr ? 12 : 8);
        if (start > bytes.size()) continue;
        std::uint32_t stored = 0;
        std::memcpy(&stored, bytes.data() + start - 4, 4);
        if (stored != length) continue;
        if (start + length > bytes.size())
            throw InputError(file + ": pixel data is truncated (" + std::to_string(bytes.size() > start ? bytes.size() - start : 0) + " of " +
                             std::to_string(length) + " bytes)");
        return;
    }
}

// Colour pixels (3 samples) to one luminance sample per pixel, so that the scalar pipeline
// works on secondary captures and colour ultrasound/endoscopy volumes:
//   RGB                        0.299 R + 0.587 G + 0.114 B (ITU-R BT.601 luma), rounded;
//   YBR_FULL, YBR_FULL_422,    their Y sample as stored (the same BT.601 luma, full range;
//   YBR_PARTIAL_422/420        partial range keeps 16..235).
// GDCM decodes JPEG-compressed YBR_FULL_422 to full-resolution interleaved samples; an
// uncompressed YBR_FULL_422 buffer holds Y0 Y1 Cb Cr per pixel pair. Planar configuration 1
// stores the samples as three planes. Returns nullopt for other interpretations.
template <class T>
std::optional<Bytes> to_luminance(const Bytes& raw, std::size_t pixels, gdcm::PhotometricInterpretation::PIType pi, int planar) {
    using PI = gdcm::PhotometricInterpretation;
    const T* in = reinterpret_cast<const T*>(raw.data());
    const std::size_t samples = raw.size() / sizeof(T);
    Bytes out(pixels * sizeof(T));
    T* o = reinterpret_cast<T*>(out.data());
    auto sample = [&](std::size_t i, int c) { return static_cast<double>(planar ? in[c * pixels + i] : in[3 * i + c]); };
    if (pi == PI::RGB) {
        if (samples != 3 * pixels) return std::nullopt;
        for (std::size_t i = 0; i < pixels; ++i)
            o[i] = static_cast<T>(std::lround(0.299 * sample(i, 0) + 0.587 * sample(i, 1) + 0.114 * sample(i, 2)));
        return out;
    }
    if (pi != PI::YBR_FULL && pi != PI::YBR_FULL_422 && pi != PI::YBR_PARTIAL_422 && pi != PI::YBR_PARTIAL_420) return std::nullopt;
    if (samples == 3 * pixels) {
        for (std::size_t i = 0; i < pixels; ++i) o[i] = static_cast<T>(sample(i, 0));
    } else if (samples == 2 * pixels && pi != PI::YBR_FULL && pixels % 2 == 0) {
        for (std::size_t i = 0; i < pixels; ++i) o[i] = in[4 * (i / 2) + i % 2];
    } else {
        return std::nullopt;
    }
    return out;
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

// GDCM swaps a big-endian OW Pixel Data's 16-bit words to native order when it reads them,
// whatever the sample size: a 32-bit sample then arrives with its two halves exchanged
// (pydicom's rtdose_expb.dcm read 23 ... 4292 Gy instead of 0.795 ... 1.254). Puts each
// sample's words back in order.
void reorder_words_of_big_endian_samples(Bytes& pixels, std::size_t sample_bytes) {
    const std::size_t words = sample_bytes / 2;
    for (std::size_t at = 0; at + sample_bytes <= pixels.size(); at += sample_bytes)
        for (std::size_t a = 0, b = words - 1; a < b; ++a, --b)
            std::swap_ranges(pixels.begin() + static_cast<std::ptrdiff_t>(at + 2 * a), pixels.begin() + static_cast<std::ptrdiff_t>(at + 2 * a + 2),
                             pixels.begin() + static_cast<std::ptrdiff_t>(at + 2 * b));
}

// The z spacing of a multi-frame RT dose from its frame offsets (the median step, with a note
// when steps vary). `reversed`: the offsets decrease, so the frames run against the slice
// normal and are read in reverse order.
double dose_frame_spacing(const std::vector<double>& offsets, std::int64_t frames, const std::string& file, std::vector<std::string>& notes,
                          bool& reversed) {
    if (static_cast<std::int64_t>(offsets.size()) != frames)
        throw InputError(file + ": Grid Frame Offset Vector (3004,000C) lists " + std::to_string(offsets.size()) + " offsets for " +
                         std::to_string(frames) + " frames");
    std::vector<double> steps;
    for (std::size_t k = 1; k < offsets.size(); ++k) steps.push_back(offsets[k] - offsets[k - 1]);
    const bool up = std::all_of(steps.begin(), steps.end(), [](double d) { return d > 0; });
    reversed = std::all_of(steps.begin(), steps.end(), [](double d) { return d < 0; });
    if (!up && !reversed)
        throw InputError(file + ": Grid Frame Offset Vector (3004,000C) neither increases nor decreases throughout; the dose frames are not one grid");
    for (double& d : steps) d = std::fabs(d);
    return median_step(steps, file + ": RT dose frame spacing", notes,
                       [](std::size_t i) { return "frames " + std::to_string(i + 1) + " and " + std::to_string(i + 2); });
}

}  // namespace

// Everything GDCM does happens here; read_dicom runs it in a child process.
static Volume read_dicom_in_process(const std::string& name, const std::vector<std::string>& files, const Progress& progress, std::int64_t frame);

namespace {

// The files of a folder (not those whose names start with a dot), sorted, or the one file.
std::vector<std::string> files_of(const std::filesystem::path& folder_or_file) {
    std::vector<std::string> files;
    std::error_code ec;
    if (std::filesystem::is_directory(folder_or_file, ec)) {
        for (const auto& e : std::filesystem::directory_iterator(folder_or_file, ec))
            if (e.is_regular_file() && e.path().filename().string()[0] != '.') files.push_back(e.path().string());
        std::sort(files.begin(), files.end());
    } else if (std::filesystem::is_regular_file(folder_or_file, ec)) {
        files.push_back(folder_or_file.string());
    }
    return files;
}

}  // namespace

Volume read_dicom_files(const std::string& name, const std::vector<std::string>& files, const Progress& progress, std::int64_t frame,
                        const std::function<void(std::string_view)>& decoder_log) {
    if (files.empty()) throw InputError(name + ": no files to read as DICOM");
    Volume v;
    // The body reports to the child's own Progress (run_in_child hands its reports on to
    // `progress` here); a --frame beyond the series is an InvalidParameter from the child.
    run_in_gdcm_child(
        name, decode_budget(files), progress, decoder_log,
        [&](int fd, const Progress& child_progress) {
            Volume r = read_dicom_in_process(name, files, child_progress, frame);
            std::vector<std::string> unused;
            check_frame(frame, r.frames, name, unused);
            r.frame = frame;
            send_volume(fd, r);
        },
        [&](int fd) { v = receive_volume(fd, name, frame); });
    return v;
}

Volume read_dicom(const std::filesystem::path& folder_or_file, const Progress& progress, std::int64_t frame,
                  const std::function<void(std::string_view)>& decoder_log) {
    return read_dicom_files(folder_or_file.string(), files_of(folder_or_file), progress, frame, decoder_log);
}

Volume read_dicom_in_process(const std::string& name, const std::vector<std::string>& files, const Progress& progress, std::int64_t frame) {

    gdcm::Scanner scanner;
    scanner.AddTag(kSeriesUid);
    scanner.AddTag(kModality);
    scanner.AddTag(kImageOrientation);
    for (const gdcm::Tag& t : {kTemporalPosition, kAcquisitionNumber, kInstanceNumber, kSopClass, kNumberOfFrames, kGridFrameOffsets}) scanner.AddTag(t);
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

    // Decode every slice first: gdcm::Image knows position and orientation for classic and
    // enhanced (functional-group) objects alike. Then sort along the first slice's normal.
    struct Decoded {
        std::string file;
        double position = 0;
        Bytes pixels;
        double slope = 1, intercept = 0;
        std::array<long long, 3> order{};  // temporal position, acquisition, instance number
        std::array<double, 3> ipp{};       // Image Position (Patient), LPS mm: of its first frame
    };
    auto number = [&](const std::string& file, const gdcm::Tag& tag) {
        const char* v = scanner.GetValue(file.c_str(), tag);
        return v ? std::atoll(v) : 0ll;
    };
    std::vector<Decoded> slices;
    std::string modality;  // of the first slice: "CT" makes presets read HU
    if (const char* m = scanner.GetValue(dicom.front().c_str(), kModality)) modality = std::string(text::trim(m));
    VolumeHeader vh;
    vh.format = "dicom";
    std::array<double, 3> normal{0, 0, 1};
    std::array<double, 6> first_orientation{};
    std::int64_t frames_per_file = 1;
    std::size_t slice_bytes = 0;
    std::string colour_note;  // the conversion of a colour series, as a warning
    std::vector<std::string> dose_notes;
    bool reversed_frames = false;  // an RT dose whose frame offsets decrease
    double first_frame_shift = 0;   // then: how far its last frame, read first, lies along the normal
    const std::string stage = "reading DICOM " + name;
    for (std::size_t i = 0; i < dicom.size(); ++i) {
        const std::string& file = dicom[i];
        const char* sop_class = scanner.GetValue(file.c_str(), kSopClass);
        const char* number_of_frames = scanner.GetValue(file.c_str(), kNumberOfFrames);
        const bool rt_dose = sop_class && text::trim(sop_class) == kRtDoseStorage;
        const bool single_frame_dose = rt_dose && (!number_of_frames || text::trim(number_of_frames).empty());
        gdcm::ImageReader reader;
        std::stringstream copy;  // outlives the reader
        open_image(reader, file, single_frame_dose, copy);
        if (!reader.Read()) throw InputError(file + ": GDCM cannot read this file as an image");
        const gdcm::Image& img = reader.GetImage();
        const gdcm::DataElement& pixel_data = reader.GetFile().GetDataSet().GetDataElement(gdcm::Tag(0x7fe0, 0x0010));
        if (const gdcm::ByteValue* bv = pixel_data.GetByteValue(); bv && !pixel_data.GetSequenceOfFragments()) require_complete_pixel_data(file, bv->GetLength());
        const auto type = gdcm_type(img.GetPixelFormat());
        if (!type) throw InputError(file + ": unsupported pixel format " + std::string(img.GetPixelFormat().GetScalarTypeAsString()));
        const int samples = img.GetPixelFormat().GetSamplesPerPixel();
        const auto pi = img.GetPhotometricInterpretation().GetType();
        if (samples != 1 && samples != 3)
            throw InputError(file + ": " + std::to_string(samples) + " samples per pixel; greyscale and 3-sample colour are supported");
        if (samples == 3 && *type != ScalarType::u8 && *type != ScalarType::u16)
            throw InputError(file + ": colour with " + std::string(scalar_name(*type)) + " samples; 8- and 16-bit colour are supported");
        const std::int64_t cols = img.GetDimension(0), rows = img.GetDimension(1);
        const std::int64_t frames = img.GetNumberOfDimensions() > 2 ? img.GetDimension(2) : 1;
        if (i == 0) {
            const double* o = img.GetDirectionCosines();
            normal = {o[1] * o[5] - o[2] * o[4], o[2] * o[3] - o[0] * o[5], o[0] * o[4] - o[1] * o[3]};
            // Rows run along o[0..2], columns along o[3..5], slices are sorted along the
            // normal: the grid's axes in LPS. GDCM fills in a default when the tag is absent.
            if (scanner.GetValue(file.c_str(), kImageOrientation) || frames > 1)
                vh.patient_axes = normalized_axes(lps_to_ras({{{o[0], o[1], o[2]}, {o[3], o[4], o[5]}, normal}}));
            vh.type = *type;
            vh.dims = {cols, rows, frames * static_cast<std::int64_t>(dicom.size())};
            frames_per_file = frames;
            vh.spacing = {img.GetSpacing(0), img.GetSpacing(1), frames > 1 ? img.GetSpacing(2) : 1.0};
            if (rt_dose) {
                // GDCM takes the first two offsets' difference; all of them must agree.
                const auto offsets = grid_frame_offsets(scanner.GetValue(file.c_str(), kGridFrameOffsets), file);
                if (frames > 1) {
                    vh.spacing[2] = dose_frame_spacing(offsets, frames, file, dose_notes, reversed_frames);
                    if (reversed_frames) first_frame_shift = offsets.back() - offsets.front();
                } else if (offsets.size() > 1) {
                    dose_notes.push_back(file + ": its Grid Frame Offset Vector lists " + std::to_string(offsets.size()) +
                                         " frame positions, but it holds one frame (no Number of Frames): read as one plane");
                }
            }
            slice_bytes = static_cast<std::size_t>(cols * rows * frames) * scalar_size(vh.type);
            checked_payload_bytes(vh, name);  // before decoding everything
        } else if (*type != vh.type || cols != vh.dims[0] || rows != vh.dims[1] || frames != frames_per_file) {
            throw InputError(file + ": " + std::to_string(cols) + " x " + std::to_string(rows) + " " + std::string(scalar_name(*type)) +
                             " differs from the first slice (" + std::to_string(vh.dims[0]) + " x " + std::to_string(vh.dims[1]) + " " +
                             std::string(scalar_name(vh.type)) + ")");
        }
        Decoded d{file, 0, Bytes(slice_bytes), img.GetSlope(), img.GetIntercept(),
                  {number(file, kTemporalPosition), number(file, kAcquisitionNumber), number(file, kInstanceNumber)}};
        if (samples == 1) {
            if (img.GetBufferLength() != slice_bytes) throw InputError(file + ": pixel data length does not match its dimensions");
            if (!img.GetBuffer(reinterpret_cast<char*>(d.pixels.data()))) throw InputError(file + ": cannot decode pixel data");
            if (reader.GetFile().GetHeader().GetDataSetTransferSyntax() == gdcm::TransferSyntax::ExplicitVRBigEndian &&
                pixel_data.GetVR() == gdcm::VR::OW && scalar_size(*type) > 2)
                reorder_words_of_big_endian_samples(d.pixels, scalar_size(*type));
            if (reversed_frames) {
                const std::size_t frame_bytes = slice_bytes / static_cast<std::size_t>(frames);
                for (std::int64_t a = 0, b = frames - 1; a < b; ++a, --b)
                    std::swap_ranges(d.pixels.begin() + static_cast<std::ptrdiff_t>(a) * static_cast<std::ptrdiff_t>(frame_bytes),
                                     d.pixels.begin() + static_cast<std::ptrdiff_t>(a + 1) * static_cast<std::ptrdiff_t>(frame_bytes),
                                     d.pixels.begin() + static_cast<std::ptrdiff_t>(b) * static_cast<std::ptrdiff_t>(frame_bytes));
            }
        } else {
            if (img.GetBufferLength() > 3 * slice_bytes) throw InputError(file + ": pixel data length does not match its dimensions");
            Bytes colour(img.GetBufferLength());
            if (!img.GetBuffer(reinterpret_cast<char*>(colour.data()))) throw InputError(file + ": cannot decode pixel data");
            const std::size_t pixels = slice_bytes / scalar_size(*type);
            const int planar = static_cast<int>(img.GetPlanarConfiguration());
            auto luma = *type == ScalarType::u8 ? to_luminance<std::uint8_t>(colour, pixels, pi, planar) : to_luminance<std::uint16_t>(colour, pixels, pi, planar);
            const char* pi_name = gdcm::PhotometricInterpretation::GetPIString(pi);
            if (!luma)
                throw InputError(file + ": colour DICOM with photometric interpretation " + std::string(pi_name ? pi_name : "unknown") + " and " +
                                 std::to_string(colour.size()) + " bytes of pixels is not supported (RGB and YBR_FULL/_422/PARTIAL are)");
            d.pixels = std::move(*luma);
            if (i == 0)
                colour_note = name + ": colour DICOM (" + std::string(text::trim(pi_name ? pi_name : "")) + ") read as luminance: " +
                              (pi == gdcm::PhotometricInterpretation::RGB ? "0.299 R + 0.587 G + 0.114 B (ITU-R BT.601)" : "its Y samples");
        }
        // One grid needs one orientation: a radial or multi-stack series is several volumes.
        const double* o = img.GetDirectionCosines();
        if (i == 0) std::copy(o, o + 6, first_orientation.begin());
        else if (!std::equal(o, o + 6, first_orientation.begin(), [](double a, double b) { return std::fabs(a - b) <= 1e-3; }))
            throw InputError(name + ": its slices lie in different orientations (Image Orientation (Patient) of " + file + " differs from " + dicom.front() +
                             "'s): a radial or multi-stack series is not one volume; open the files of one stack");
        const double* p = img.GetOrigin();
        d.position = p[0] * normal[0] + p[1] * normal[1] + p[2] * normal[2];
        d.ipp = {p[0], p[1], p[2]};
        slices.push_back(std::move(d));
        progress.report(stage, static_cast<double>(i + 1) / static_cast<double>(dicom.size()));
        progress.throw_if_cancelled(stage);
    }
    std::stable_sort(slices.begin(), slices.end(), [](const Decoded& a, const Decoded& b) { return a.position < b.position; });
    // Slices that share a position: a 4-D series (time points, cardiac phases) when every
    // position holds as many, in the order of their temporal position, acquisition and
    // instance numbers; --frame picks the volume.
    std::vector<std::size_t> starts{0};  // of each position's run of slices
    for (std::size_t i = 1; i < slices.size(); ++i)
        if (std::fabs(slices[i].position - slices[i - 1].position) >= 1e-6) starts.push_back(i);
    starts.push_back(slices.size());
    const std::size_t frames = starts[1] - starts[0];
    for (std::size_t k = 1; k + 1 < starts.size(); ++k)
        if (starts[k + 1] - starts[k] != frames) {
            const std::size_t a = starts[k] - 1, b = starts[k];
            throw InputError(name + ": positions hold different numbers of slices (" + std::to_string(frames) + " at " + slices[0].file + ", " +
                             std::to_string(starts[k + 1] - starts[k]) + " at " + slices[b].file + "; " + slices[a].file +
                             " is the last of the one before): not one volume, nor one 4-D series");
        }
    if (frames > 1 && frames_per_file > 1)
        throw InputError(name + ": multi-frame files that repeat each position (" + slices[0].file + ") are not supported; give one file per slice");
    std::vector<std::string> warnings;
    if (frame < 0 || frame >= static_cast<std::int64_t>(frames)) {  // read_dicom reports it
        Volume none;
        none.frames = static_cast<std::int64_t>(frames);
        return none;
    }
    check_frame(frame, static_cast<std::int64_t>(frames), name, warnings);
    if (frames > 1) {
        std::vector<Decoded> chosen;
        for (std::size_t k = 0; k + 1 < starts.size(); ++k) {
            auto first = slices.begin() + static_cast<std::ptrdiff_t>(starts[k]), last = slices.begin() + static_cast<std::ptrdiff_t>(starts[k + 1]);
            std::sort(first, last, [](const Decoded& a, const Decoded& b) { return std::tie(a.order, a.file) < std::tie(b.order, b.file); });
            chosen.push_back(std::move(*(first + frame)));
        }
        slices = std::move(chosen);
        vh.dims[2] = static_cast<std::int64_t>(slices.size()) * frames_per_file;
    }
    if (!colour_note.empty()) warnings.push_back(colour_note);
    warnings.insert(warnings.end(), dose_notes.begin(), dose_notes.end());
    Bytes payload;
    payload.reserve(slice_bytes * slices.size());
    std::vector<std::pair<double, double>> rescale;  // per slice (slope, intercept)
    for (Decoded& d : slices) {
        payload.insert(payload.end(), d.pixels.begin(), d.pixels.end());
        Bytes().swap(d.pixels);
        rescale.emplace_back(d.slope, d.intercept);
    }
    if (slices.size() > 1) {
        // Slice spacing from positions: the median step, and a warning if steps vary.
        std::vector<double> steps;
        for (std::size_t i = 1; i < slices.size(); ++i) steps.push_back(slices[i].position - slices[i - 1].position);
        vh.spacing[2] = median_step(steps, name + ": slice spacing", warnings, [&](std::size_t i) {
            return std::filesystem::path(slices[i].file).filename().string() + " and " + std::filesystem::path(slices[i + 1].file).filename().string();
        });
    }
    vh.warnings = warnings;
    // The volume's first voxel: the first slice in its order (after sorting along the normal
    // and choosing the frame), at the first frame it holds: an RT dose read last frame first
    // starts first_frame_shift along the normal. LPS to RAS, as the axes.
    if (vh.patient_axes) {
        std::array<double, 3> o = slices.front().ipp;
        const double n = std::sqrt(normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]);
        for (std::size_t k = 0; k < 3; ++k) o[k] += first_frame_shift * normal[k] / n;
        if (std::isfinite(o[0]) && std::isfinite(o[1]) && std::isfinite(o[2])) vh.origin = std::array<double, 3>{-o[0], -o[1], o[2]};
    }

    const bool uniform = std::all_of(rescale.begin(), rescale.end(), [&](const auto& r) { return r == rescale[0]; });
    if (uniform) {
        vh.slope = rescale[0].first;
        vh.intercept = rescale[0].second;
        Volume v = make_volume(std::move(vh), std::move(payload), name);
        v.frames = static_cast<std::int64_t>(frames);
        v.modality = modality;
        return v;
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
    raw.frames = static_cast<std::int64_t>(frames);
    raw.modality = modality;
    return raw;
}

}  // namespace vistf::io
