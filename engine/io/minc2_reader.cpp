// MINC 2: an HDF5 file (MINC 2.0 File Format Reference) read through the HDF5 C library
// from the bytes in memory (a file image on the core driver: no file system, so the fuzz
// target drives it as the other readers). The image is /minc-2.0/image/0/image, its
// dimensions named in order by its "dimorder" attribute and described by the datasets of
// /minc-2.0/dimensions (step, start, direction_cosines, spacing); image-min and image-max
// sit beside it with their own dimorder. Only the frame asked for is read (a hyperslab).
// The HDF5 library of Debian is built without thread safety: one reader at a time. It runs in
// a forked child (child_process.hpp): libhdf5 1.10.8 reads past its buffers on some malformed
// files (tests/corpus/hdf5_faults), which must end the child, not vistf.
#include <hdf5.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <optional>
#include <tuple>
#include <string>
#include <vector>

#include "engine/io/child_process.hpp"
#include "engine/io/minc.hpp"
#include "engine/io/payload.hpp"
#include "engine/io/readers.hpp"
#include "engine/io/volume_wire.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"

namespace vistf::io {

namespace {

// An HDF5 identifier, closed when it goes out of scope.
class Handle {
public:
    Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    ~Handle() {
        if (id_ >= 0) close_(id_);
    }
    hid_t get() const { return id_; }
    bool ok() const { return id_ >= 0; }

private:
    hid_t id_;
    herr_t (*close_)(hid_t);
};

bool has_link(hid_t loc, const std::string& path) {
    // H5Lexists fails (< 0) rather than saying no when a parent is missing: test each part.
    std::string so_far;
    for (std::string_view part : text::split(path, "/")) {
        so_far += "/" + std::string(part);
        if (H5Lexists(loc, so_far.c_str(), H5P_DEFAULT) <= 0) return false;
    }
    return true;
}

std::optional<std::string> string_attribute(hid_t obj, const char* attr) {
    if (H5Aexists(obj, attr) <= 0) return std::nullopt;
    const Handle a(H5Aopen(obj, attr, H5P_DEFAULT), H5Aclose);
    if (!a.ok()) return std::nullopt;
    const Handle type(H5Aget_type(a.get()), H5Tclose);
    const Handle space(H5Aget_space(a.get()), H5Sclose);
    if (!type.ok() || !space.ok() || H5Tget_class(type.get()) != H5T_STRING || H5Sget_simple_extent_npoints(space.get()) != 1) return std::nullopt;
    const Handle memtype(H5Tcopy(H5T_C_S1), H5Tclose);
    if (H5Tis_variable_str(type.get()) > 0) {
        char* s = nullptr;
        if (H5Tset_size(memtype.get(), H5T_VARIABLE) < 0 || H5Aread(a.get(), memtype.get(), &s) < 0) return std::nullopt;
        std::string out = s ? s : "";
        H5free_memory(s);
        return out;
    }
    const std::size_t n = H5Tget_size(type.get());
    if (n == 0 || n > (1u << 20)) return std::nullopt;
    // One byte more than stored: a null-padded string of n characters (h5py's fixed-length
    // bytes) needs n + 1 as a null-terminated one.
    std::string out(n + 1, '\0');
    if (H5Tset_size(memtype.get(), n + 1) < 0 || H5Aread(a.get(), memtype.get(), out.data()) < 0) return std::nullopt;
    out.resize(std::min(out.find('\0'), out.size()));
    return out;
}

// A numeric attribute of at most `max_values` values, as doubles; empty when absent or not numeric.
std::vector<double> number_attribute(hid_t obj, const char* attr, std::size_t max_values) {
    if (H5Aexists(obj, attr) <= 0) return {};
    const Handle a(H5Aopen(obj, attr, H5P_DEFAULT), H5Aclose);
    if (!a.ok()) return {};
    const Handle type(H5Aget_type(a.get()), H5Tclose);
    const Handle space(H5Aget_space(a.get()), H5Sclose);
    if (!type.ok() || !space.ok()) return {};
    const H5T_class_t c = H5Tget_class(type.get());
    const hssize_t n = H5Sget_simple_extent_npoints(space.get());
    if ((c != H5T_INTEGER && c != H5T_FLOAT) || n < 1 || static_cast<std::size_t>(n) > max_values) return {};
    std::vector<double> out(static_cast<std::size_t>(n));
    if (H5Aread(a.get(), H5T_NATIVE_DOUBLE, out.data()) < 0) return {};
    return out;
}

// The names of "dimorder", as nibabel takes them: split at commas, as many as the rank.
std::vector<std::string> dimorder(hid_t obj, std::size_t rank, const std::string& what, const std::string& name) {
    const auto order = string_attribute(obj, "dimorder");
    if (!order) {
        if (rank == 0) return {};
        throw InputError(name + ": " + what + " has no dimorder attribute naming its " + std::to_string(rank) + " dimensions");
    }
    std::vector<std::string> names;
    for (std::string_view s : text::split(*order, ",")) names.emplace_back(text::trim(s));
    if (names.size() < rank) throw InputError(name + ": " + what + "'s dimorder \"" + *order + "\" names fewer than its " + std::to_string(rank) + " dimensions");
    names.resize(rank);
    for (const std::string& n : names)
        if (n.empty() || n.find('/') != std::string::npos || n == "." || n == "..") throw InputError(name + ": " + what + "'s dimorder names an invalid dimension \"" + n + "\"");
    return names;
}

std::vector<hsize_t> extent(hid_t dataset, const std::string& what, const std::string& name) {
    const Handle space(H5Dget_space(dataset), H5Sclose);
    const int rank = space.ok() ? H5Sget_simple_extent_ndims(space.get()) : -1;
    if (rank < 0 || rank > 8) throw InputError(name + ": " + what + " has an unreadable or absurd shape");
    std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
    if (rank > 0 && H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr) < 0) throw InputError(name + ": " + what + " has an unreadable shape");
    return dims;
}

// A whole small dataset (image-min, image-max) as doubles, with its dimension names.
std::pair<std::vector<std::string>, std::vector<double>> scale_dataset(hid_t file, const char* path, const std::string& name) {
    const Handle ds(H5Dopen2(file, path, H5P_DEFAULT), H5Dclose);
    if (!ds.ok()) throw InputError(name + ": cannot open " + path);
    const auto dims = extent(ds.get(), path, name);
    std::size_t n = 1;
    for (hsize_t d : dims) {
        if (d == 0 || d > (1u << 24) || n > (1u << 24) / d) throw InputError(name + ": " + path + " is absurdly large");
        n *= static_cast<std::size_t>(d);
    }
    const Handle type(H5Dget_type(ds.get()), H5Tclose);
    const H5T_class_t c = type.ok() ? H5Tget_class(type.get()) : H5T_NO_CLASS;
    if (c != H5T_INTEGER && c != H5T_FLOAT) throw InputError(name + ": " + path + " is not numeric");
    std::vector<double> values(n);
    if (H5Dread(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) throw InputError(name + ": cannot read " + path);
    return {dimorder(ds.get(), dims.size(), path, name), std::move(values)};
}

struct NativeType {
    ScalarType type;
    hid_t hdf5;
};

NativeType image_type(hid_t dataset, const std::string& name) {
    const Handle t(H5Dget_type(dataset), H5Tclose);
    if (!t.ok()) throw InputError(name + ": the image's type is unreadable");
    const H5T_class_t c = H5Tget_class(t.get());
    const std::size_t size = H5Tget_size(t.get());
    if (c == H5T_FLOAT && size == 4) return {ScalarType::f32, H5T_NATIVE_FLOAT};
    if (c == H5T_FLOAT && size == 8) return {ScalarType::f64, H5T_NATIVE_DOUBLE};
    if (c == H5T_INTEGER) {
        const bool is_signed = H5Tget_sign(t.get()) == H5T_SGN_2;
        if (size == 1) return is_signed ? NativeType{ScalarType::i8, H5T_NATIVE_SCHAR} : NativeType{ScalarType::u8, H5T_NATIVE_UCHAR};
        if (size == 2) return is_signed ? NativeType{ScalarType::i16, H5T_NATIVE_SHORT} : NativeType{ScalarType::u16, H5T_NATIVE_USHORT};
        if (size == 4) return is_signed ? NativeType{ScalarType::i32, H5T_NATIVE_INT} : NativeType{ScalarType::u32, H5T_NATIVE_UINT};
    }
    throw InputError(name + ": unsupported MINC 2 image type (class " + std::to_string(static_cast<int>(c)) + ", " + std::to_string(size) + " bytes)");
}

Volume read_hdf5(ByteView file, const std::string& name, std::int64_t frame) {
    static std::atomic<unsigned> serial{0};
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors become InputErrors, not stderr
    const Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
    // The core driver on a copy of the bytes; never written back.
    if (!fapl.ok() || H5Pset_fapl_core(fapl.get(), 1 << 16, 0) < 0 ||
        H5Pset_file_image(fapl.get(), const_cast<std::byte*>(file.data()), file.size()) < 0)
        throw InputError(name + ": cannot hand the MINC 2 file to HDF5");
    const std::string image_name = "vistf-minc2-image-" + std::to_string(serial++);
    const Handle f(H5Fopen(image_name.c_str(), H5F_ACC_RDONLY, fapl.get()), H5Fclose);
    if (!f.ok()) throw InputError(name + ": not a readable HDF5 file (MINC 2)");
    const char* image_path = "/minc-2.0/image/0/image";
    if (!has_link(f.get(), image_path)) throw InputError(name + ": an HDF5 file without " + image_path + ": not MINC 2");
    const Handle ds(H5Dopen2(f.get(), image_path, H5P_DEFAULT), H5Dclose);
    if (!ds.ok()) throw InputError(name + ": " + image_path + " is not a dataset");
    const NativeType type = image_type(ds.get(), name);
    const std::vector<hsize_t> shape = extent(ds.get(), "the image", name);
    const std::vector<std::string> names = dimorder(ds.get(), shape.size(), "the image", name);

    MincImage m;
    m.type = type.type;
    m.big_endian = std::endian::native == std::endian::big;  // HDF5 converts to native order
    for (std::size_t k = 0; k < shape.size(); ++k) {
        MincDimension d;
        d.name = names[k];
        d.length = static_cast<std::int64_t>(std::min<hsize_t>(shape[k], hsize_t{1} << 40));
        const std::string path = "/minc-2.0/dimensions/" + d.name;
        if (has_link(f.get(), path)) {
            const Handle dim(H5Oopen(f.get(), path.c_str(), H5P_DEFAULT), H5Oclose);
            if (dim.ok()) {
                if (const auto v = number_attribute(dim.get(), "step", 1); !v.empty()) d.step = v[0];
                if (const auto v = number_attribute(dim.get(), "start", 1); !v.empty()) d.start = v[0];
                if (const auto v = number_attribute(dim.get(), "direction_cosines", 3); v.size() == 3) d.direction_cosines = {{v[0], v[1], v[2]}};
                if (const auto s = string_attribute(dim.get(), "spacing")) d.irregular = s->rfind("irregular", 0) == 0;
            }
        }
        if ((d.step && !std::isfinite(*d.step)) || (d.start && !std::isfinite(*d.start))) throw InputError(name + ": dimension " + d.name + " has a non-finite step or start");
        m.dims.push_back(std::move(d));
    }
    const std::int64_t frames = minc_frames(m.dims, name);
    {
        std::vector<std::string> unused;
        check_frame(frame, frames, name, unused);
    }
    // This frame: a hyperslab of one along the leading (non-spatial) dimensions.
    const std::size_t rank = shape.size(), lead = rank - 3;
    std::vector<hsize_t> start(rank, 0), count(shape);
    for (std::size_t k = lead, rest = static_cast<std::size_t>(frame); k-- > 0;) {
        start[k] = rest % shape[k];
        rest /= shape[k];
        count[k] = 1;
    }
    VolumeHeader probe;
    probe.type = m.type;
    probe.dims = {m.dims[rank - 1].length, m.dims[rank - 2].length, m.dims[rank - 3].length};
    const std::size_t bytes = checked_payload_bytes(probe, name);
    // A chunked dataset's chunk is allocated whole when read: bound it as the volume is.
    const Handle dcpl(H5Dget_create_plist(ds.get()), H5Pclose);
    if (dcpl.ok() && H5Pget_layout(dcpl.get()) == H5D_CHUNKED) {
        std::vector<hsize_t> chunk(rank);
        if (H5Pget_chunk(dcpl.get(), static_cast<int>(rank), chunk.data()) != static_cast<int>(rank)) throw InputError(name + ": unreadable chunk shape");
        // Its spatial part as one volume; a chunk may span frames, up to the volume limit.
        long double spatial = static_cast<long double>(scalar_size(m.type)), whole = spatial;
        for (std::size_t k = 0; k < rank; ++k) {
            whole *= static_cast<long double>(chunk[k]);
            if (k + 3 >= rank) spatial *= static_cast<long double>(chunk[k]);
        }
        if (spatial > static_cast<long double>(std::max<std::size_t>(bytes, 1u << 20)) || whole > static_cast<long double>(max_volume_bytes()))
            throw InputError(name + ": HDF5 chunks of " + format_bytes(static_cast<double>(whole)) + " are larger than the volume");
    }
    m.data.resize(bytes);
    const Handle filespace(H5Dget_space(ds.get()), H5Sclose);
    const Handle memspace(H5Screate_simple(static_cast<int>(rank), count.data(), nullptr), H5Sclose);
    if (!filespace.ok() || !memspace.ok() || H5Sselect_hyperslab(filespace.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr) < 0 ||
        H5Dread(ds.get(), type.hdf5, memspace.get(), filespace.get(), H5P_DEFAULT, m.data.data()) < 0)
        throw InputError(name + ": cannot read the image data (truncated or corrupt HDF5)");

    if (const auto vr = number_attribute(ds.get(), "valid_range", 2); vr.size() == 2) m.valid_range = {{std::min(vr[0], vr[1]), std::max(vr[0], vr[1])}};
    const char* min_path = "/minc-2.0/image/0/image-min";
    const char* max_path = "/minc-2.0/image/0/image-max";
    if (!is_float(m.type) && has_link(f.get(), min_path) && has_link(f.get(), max_path)) {
        m.has_min_max = true;
        std::tie(m.min_dims, m.image_min) = scale_dataset(f.get(), min_path, name);
        std::tie(m.max_dims, m.image_max) = scale_dataset(f.get(), max_path, name);
    }
    return minc_volume(std::move(m), frame, "minc2", name);
}

}  // namespace

Volume read_minc2(ByteView file, const std::string& name, std::int64_t frame) {
    if (file.size() < 8 || as_text(file.subspan(0, 8)) != std::string_view("\x89HDF\r\n\x1a\n", 8))
        throw InputError(name + ": not a MINC 2 file (no HDF5 signature)");
    const ChildTask task{.name = name,
                         .budget = child_memory_budget(file.size()),
                         .library = "the HDF5 library",
                         .after_crash = " on this MINC 2 file; it is malformed",
                         .failed = "the HDF5 library failed on this MINC 2 file; it is malformed",
                         .work = "reading",
                         .oom_cause = "the HDF5 file is probably malformed",
                         .stage = "reading " + name,
                         .setup = {}};
    // HDF5's own error stacks on stderr are dropped: vistf's message names the file.
    Volume v;
    run_in_child(task, Progress::none(), {}, [&](int fd, const Progress&) { send_volume(fd, read_hdf5(file, name, frame)); },
                 [&](int fd) { v = receive_volume(fd, name, frame); });
    return v;
}

}  // namespace vistf::io
