#include "engine/io/volume_reader.hpp"

#include "engine/io/dicomdir.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"

namespace vistf::io {

namespace {

bool ends_with(const std::string& s, const char* suffix) {
    const std::string suf(suffix);
    return s.size() >= suf.size() && text::lower(s.substr(s.size() - suf.size())) == suf;
}

// The format a file's first bytes announce ("" when they announce none). A gzip'd file is
// looked into: NIfTI (.nii.gz) and FreeSurfer MGZ are the whole-file gzip formats read here;
// "gzip" when its start does not tell which.
std::string format_from_magic(ByteView b, const std::string& name) {
    if (is_gzip(b)) {
        Bytes head;
        try {
            head = inflate(b, 544, name, /*allow_short=*/true);
        } catch (const InputError&) {
            return "gzip";  // the reader the name picks reports the broken stream
        }
        const std::string inner = format_from_magic(head, name);
        return inner == "mgh" || inner == "nifti" ? inner : "gzip";
    }
    const std::string_view t = as_text(b.subspan(0, std::min<std::size_t>(b.size(), 512)));
    if (t.substr(0, 7) == "NRRD000") return "nrrd";
    if (t.find("<VTKFile") != std::string_view::npos) return "vti";
    if (t.substr(0, 5) == "11111") return "slc";
    if (b.size() >= 4) {
        const std::int32_t le = load_le<std::int32_t>(b.data()), be = load_swapped<std::int32_t>(b.data());
        if (b.size() >= 348 && (le == 348 || be == 348) && (t.substr(344, 3) == "n+1" || t.substr(344, 3) == "ni1")) return "nifti";
        if (b.size() >= 12 && (le == 540 || be == 540) && (t.substr(4, 3) == "n+2" || t.substr(4, 3) == "ni2")) return "nifti";
        // MGH: version 1 big-endian, then three positive dimensions (checked on a prefix
        // too, so that a cut .mgz is still recognised and reported as such).
        if (b.size() >= 16 && be == 1 && load_swapped<std::int32_t>(b.data() + 4) > 0 && load_swapped<std::int32_t>(b.data() + 8) > 0 &&
            load_swapped<std::int32_t>(b.data() + 12) > 0)
            return "mgh";
    }
    // MINC 2 is HDF5, MINC 1 netCDF classic (CDF-1 or CDF-2); PAR headers are text.
    if (t.substr(0, 8) == std::string_view("\x89HDF\r\n\x1a\n", 8)) return "minc2";
    if (t.substr(0, 3) == "CDF" && t.size() >= 4 && (t[3] == '\x01' || t[3] == '\x02')) return "minc1";
    if (t.substr(0, 30) == "# === DATA DESCRIPTION FILE ==") return "parrec";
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

std::string format_from_extension(const std::filesystem::path& path) {
    const std::string s = path.filename().string();
    if (ends_with(s, ".nii") || ends_with(s, ".nii.gz") || ends_with(s, ".hdr")) return "nifti";
    if (ends_with(s, ".mgh") || ends_with(s, ".mgz")) return "mgh";
    if (ends_with(s, ".nrrd") || ends_with(s, ".nhdr")) return "nrrd";
    if (ends_with(s, ".mha") || ends_with(s, ".mhd")) return "metaimage";
    if (ends_with(s, ".vti")) return "vti";
    if (ends_with(s, ".slc")) return "slc";
    if (ends_with(s, ".dcm")) return "dicom";
    if (ends_with(s, ".par") || ends_with(s, ".rec")) return "parrec";
    if (ends_with(s, ".mnc")) return "minc";
    return "";
}

Volume read_volume(const std::filesystem::path& path, const ReadOptions& options) {
    const std::string name = path.string();
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw InputError(name + ": no such file or folder");
    const Progress& progress = options.progress ? *options.progress : Progress::none();
    if (options.frame != 0 && options.raw) throw InvalidParameter("frame", options.frame, "0 (" + name + " holds one volume)");
    // A DICOMDIR (or a folder holding one, a disc's root): the series it lists, by --series.
    if (const auto dicomdir = options.raw ? std::nullopt : dicomdir_at(path))
        return read_dicomdir_series(*dicomdir, options.series, progress, options.frame, options.decoder_log);
    if (!options.series.empty()) throw InputError(name + ": --series picks a series of a DICOMDIR, and this is no DICOMDIR");
    if (std::filesystem::is_directory(path, ec)) return read_dicom(path, progress, options.frame, options.decoder_log);
    const Bytes bytes = read_file(path);
    if (options.raw) return read_raw(bytes, name, *options.raw);
    // What the bytes say first; the name only where they say nothing (headers without magic).
    std::string format = format_from_magic(bytes, name);
    if (format.empty() || format == "gzip") {
        const std::string by_name = format_from_extension(path);
        format = !by_name.empty() ? by_name : format == "gzip" ? "nifti" : "";  // .nii.gz is the usual gzip'd volume
    }
    if (ends_with(name, ".rec")) format = "parrec";  // raw voxels: whatever their first bytes look like
    if (format == "dicom") return read_dicom(path, progress, options.frame, options.decoder_log);
    if (format == "nifti") return read_nifti(bytes, name, loader_beside(path), progress, options.frame);
    if (format == "mgh") return read_mgh(bytes, name, progress, options.frame);
    if (format == "nrrd") return read_nrrd(bytes, name, loader_beside(path), progress, options.frame);
    if (format == "metaimage") return read_metaimage(bytes, name, loader_beside(path), progress, options.frame);
    if (format == "parrec") {
        // Given the REC, read the PAR beside it (the same name with .PAR or .par).
        std::filesystem::path par = path;
        if (ends_with(name, ".rec")) {
            const std::string stem = name.substr(0, name.size() - 4);
            par = stem + (name.back() == 'C' ? ".PAR" : ".par");
            if (!std::filesystem::exists(par, ec)) par = stem + (name.back() == 'C' ? ".par" : ".PAR");
            if (!std::filesystem::exists(par, ec)) throw InputError(name + ": a REC file without its PAR header beside it");
            return read_parrec(read_file(par), par.string(), loader_beside(par), progress, options.frame);
        }
        return read_parrec(bytes, name, loader_beside(path), progress, options.frame);
    }
    if (format == "minc2") return read_minc2(bytes, name, options.frame);
    if (format == "minc1" || format == "minc") return read_minc1(bytes, name, options.frame);
    if (options.frame != 0 && !format.empty())
        throw InvalidParameter("frame", options.frame, "0 (" + name + " holds one volume)");
    if (format == "vti") return read_vti(bytes, name);
    if (format == "slc") return read_slc(bytes, name);
    throw InputError("unknown volume format '" + name + "' (known: .nii .nii.gz .hdr/.img .mgz .mgh .nrrd .nhdr .mha .mhd .vti .slc .PAR/.REC .mnc, "
                     "DICOM files or folders, a DICOMDIR, raw with --dims and --type)");
}

}  // namespace vistf::io
