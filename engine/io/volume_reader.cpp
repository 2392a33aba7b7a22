#include "engine/io/volume_reader.hpp"

#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"

namespace vistf::io {

namespace {

bool ends_with(const std::string& s, const char* suffix) {
    const std::string suf(suffix);
    return s.size() >= suf.size() && text::lower(s.substr(s.size() - suf.size())) == suf;
}

std::string format_from_magic(ByteView b) {
    const std::string_view t = as_text(b.subspan(0, std::min<std::size_t>(b.size(), 512)));
    if (t.substr(0, 7) == "NRRD000") return "nrrd";
    if (t.find("<VTKFile") != std::string_view::npos) return "vti";
    if (t.substr(0, 5) == "11111") return "slc";
    if (b.size() >= 348 && (t.substr(344, 3) == "n+1" || t.substr(344, 3) == "ni1")) return "nifti";
    if (is_gzip(b)) return "nifti";  // the one gzip'd whole-file format we read
    if (b.size() >= 132 && t.substr(128, 4) == "DICM") return "dicom";
    if (text::starts_with_nocase(t, "ObjectType") || text::starts_with_nocase(t, "NDims")) return "metaimage";
    return "";
}

DataFileLoader loader_beside(const std::filesystem::path& header) {
    const std::filesystem::path dir = header.has_parent_path() ? header.parent_path() : ".";
    return [dir, header](const std::string& file) {
        const std::filesystem::path p = std::filesystem::path(file).is_absolute() ? std::filesystem::path(file) : dir / file;
        try {
            return read_file(p);
        } catch (const InputError& e) {
            // Name the header too: that is the file the user gave us.
            throw InputError(header.string() + ": data file \"" + file + "\": " + e.what());
        }
    };
}

}  // namespace

std::string detect_format(const std::filesystem::path& path, const ReadOptions& options) {
    if (options.raw) return "raw";
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) return "dicom";
    const std::string s = path.filename().string();
    if (ends_with(s, ".nii") || ends_with(s, ".nii.gz") || ends_with(s, ".hdr")) return "nifti";
    if (ends_with(s, ".nrrd") || ends_with(s, ".nhdr")) return "nrrd";
    if (ends_with(s, ".mha") || ends_with(s, ".mhd")) return "metaimage";
    if (ends_with(s, ".vti")) return "vti";
    if (ends_with(s, ".slc")) return "slc";
    if (ends_with(s, ".dcm")) return "dicom";
    return "";
}

Volume read_volume(const std::filesystem::path& path, const ReadOptions& options) {
    const std::string name = path.string();
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw InputError(name + ": no such file or folder");
    std::string format = detect_format(path, options);
    const Progress& progress = options.progress ? *options.progress : Progress::none();
    if (format == "dicom") return read_dicom(path, progress);
    const Bytes bytes = read_file(path);
    if (format.empty()) format = format_from_magic(bytes);
    if (format == "dicom") return read_dicom(path, progress);
    if (format == "raw") return read_raw(bytes, name, *options.raw);
    if (format == "nifti") return read_nifti(bytes, name, loader_beside(path), progress);
    if (format == "nrrd") return read_nrrd(bytes, name, loader_beside(path), progress);
    if (format == "metaimage") return read_metaimage(bytes, name, loader_beside(path), progress);
    if (format == "vti") return read_vti(bytes, name);
    if (format == "slc") return read_slc(bytes, name);
    throw InputError(name + ": unknown volume format (supported: .nii .nii.gz .hdr/.img .nrrd .nhdr .mha .mhd .vti .slc, "
                     "a DICOM folder, or raw with --dims and --type)");
}

}  // namespace vistf::io
