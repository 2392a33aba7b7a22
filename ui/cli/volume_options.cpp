#include "ui/cli/volume_options.hpp"

#include <cstdio>

#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"

namespace vistf::cli {

const char* const kVolumeOptionsHelp =
    "  --frame N             of a 4-D file (NIfTI, MGH, NRRD, MetaImage, PAR/REC, MINC, a\n"
    "                        DICOM series whose positions repeat), the volume to read (default 0)\n"
    "  --series N|UID        of a DICOMDIR (or a disc's folder holding one), the series to\n"
    "                        read: N as `vistf info DICOMDIR` lists them, or a Series\n"
    "                        Instance UID (needed when it lists more than one)\n"
    "Raw volumes (no header) need their layout:\n"
    "  --dims XxYxZ          voxels along x, y, z (e.g. 256x256x128)\n"
    "  --type T              u8 i8 u16 i16 u32 i32 f32 f64\n"
    "  --spacing SX,SY,SZ    voxel size in mm (default 1,1,1)\n"
    "  --endian little|big   byte order (default little)\n"
    "  --header-bytes N      bytes to skip before the voxels (default 0)\n";

io::ReadOptions parse_volume_options(ArgParser& args, const GlobalOptions& global) {
    io::ReadOptions o;
    o.progress = global.progress;
    if (global.verbose)
        o.decoder_log = [](std::string_view text) {
            std::fprintf(stderr, "the DICOM decoder (GDCM) printed:\n%.*s%s", static_cast<int>(text.size()), text.data(), text.ends_with('\n') ? "" : "\n");
        };
    if (const auto f = args.value("--frame")) {
        // Its upper bound is the file's frame count, which the reader checks once it has it.
        const auto n = text::parse_int(*f);
        if (!n || *n < 0) throw UsageError("--frame must be a frame number (0 is the first; the file says how many it holds), got \"" + *f + "\"");
        o.frame = *n;
    }
    if (const auto s = args.value("--series")) {
        // Checked against the DICOMDIR's series once it is read (an InputError listing them).
        if (text::trim(*s).empty()) throw UsageError("--series needs a series number (as vistf info DICOMDIR lists them) or a Series Instance UID");
        o.series = *s;
    }
    const auto dims = args.value("--dims");
    const auto type = args.value("--type");
    const auto spacing = args.value("--spacing");
    const auto endian = args.value("--endian");
    const auto header = args.integer("--header-bytes", 0, 1ll << 40);
    if (!dims && !type) {
        if (spacing || endian || header) throw UsageError("--spacing, --endian and --header-bytes need --dims and --type (raw input)");
        return o;
    }
    if (!dims || !type) throw UsageError("raw input needs both --dims and --type");
    io::RawLayout raw;
    const auto d = text::split(*dims, "x,");
    if (d.size() != 3) throw UsageError("--dims must be XxYxZ, got \"" + *dims + "\"");
    for (int a = 0; a < 3; ++a) {
        const auto v = text::parse_int(d[a]);
        if (!v || *v < 1 || *v > (1 << 20)) throw UsageError("--dims: each size must be an integer in [1, 1048576], got \"" + *dims + "\"");
        raw.dims[a] = *v;
    }
    const auto t = parse_scalar_type(*type);
    if (!t) throw UsageError("--type must be one of u8 i8 u16 i16 u32 i32 f32 f64, got \"" + *type + "\"");
    raw.type = *t;
    if (spacing) {
        const auto s = text::parse_doubles(*spacing, 3);
        if (!s || !((*s)[0] > 0 && (*s)[1] > 0 && (*s)[2] > 0)) throw UsageError("--spacing must be three positive numbers SX,SY,SZ");
        raw.spacing = {(*s)[0], (*s)[1], (*s)[2]};
    }
    if (endian) {
        if (*endian != "little" && *endian != "big") throw UsageError("--endian must be little or big");
        raw.big_endian = *endian == "big";
    }
    raw.header_bytes = header ? static_cast<std::size_t>(*header) : 0;
    o.raw = raw;
    return o;
}

}  // namespace vistf::cli
