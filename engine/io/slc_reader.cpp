// VolVis SLC (.slc): ASCII header, an RGB icon to skip, then 8-bit slices either raw or
// run-length encoded. Layout as read by VTK's vtkSLCReader.
#include <string>

#include "engine/io/payload.hpp"
#include "engine/io/readers.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"

namespace vistf::io {

namespace {

class Cursor {
public:
    Cursor(ByteView b, const std::string& name) : b_(b), name_(name) {}
    std::string_view token(const char* what) {
        while (pos_ < b_.size() && std::isspace(static_cast<unsigned char>(b_[pos_]))) ++pos_;
        const std::size_t start = pos_;
        while (pos_ < b_.size() && !std::isspace(static_cast<unsigned char>(b_[pos_])) && pos_ - start < 64) ++pos_;
        if (start == pos_) throw InputError(name_ + ": file ends before the " + what);
        return as_text(b_.subspan(start, pos_ - start));
    }
    std::int64_t integer(const char* what) {
        const auto v = text::parse_int(token(what));
        if (!v) throw InputError(name_ + ": malformed " + what);
        return *v;
    }
    double real(const char* what) {
        const auto v = text::parse_double(token(what));
        if (!v) throw InputError(name_ + ": malformed " + what);
        return *v;
    }
    /// Skips whitespace and one literal 'X' that precedes a binary block; the block starts
    /// right after it.
    void expect_x(const char* what) {
        while (pos_ < b_.size() && std::isspace(static_cast<unsigned char>(b_[pos_]))) ++pos_;
        if (pos_ >= b_.size() || b_[pos_] != std::byte{'X'}) throw InputError(name_ + ": expected 'X' before the " + what);
        ++pos_;
    }
    ByteView take(std::size_t n, const char* what) {
        if (n > b_.size() - pos_) throw InputError(name_ + ": " + what + " is truncated");
        const ByteView out = b_.subspan(pos_, n);
        pos_ += n;
        return out;
    }

private:
    ByteView b_;
    std::string name_;
    std::size_t pos_ = 0;
};

// 8-bit RLE: a control byte c; c & 0x7f is a count (0 ends the slice); with the high bit
// set that many literal bytes follow, else one byte repeated that many times.
void decode_rle(ByteView in, std::byte* out, std::size_t size, const std::string& name, std::int64_t z) {
    std::size_t i = 0, o = 0;
    while (i < in.size()) {
        const auto c = static_cast<unsigned>(in[i++]);
        const std::size_t count = c & 0x7f;
        if (count == 0) break;
        if (o + count > size) throw InputError(name + ": RLE data of slice " + std::to_string(z) + " overflows the slice");
        if (c & 0x80) {
            if (i + count > in.size()) throw InputError(name + ": RLE data of slice " + std::to_string(z) + " is truncated");
            std::copy(in.begin() + static_cast<std::ptrdiff_t>(i), in.begin() + static_cast<std::ptrdiff_t>(i + count), out + o);
            i += count;
        } else {
            if (i >= in.size()) throw InputError(name + ": RLE data of slice " + std::to_string(z) + " is truncated");
            std::fill(out + o, out + o + count, in[i++]);
        }
        o += count;
    }
    if (o != size) throw InputError(name + ": slice " + std::to_string(z) + " decodes to " + std::to_string(o) + " of " + std::to_string(size) + " voxels");
}

}  // namespace

Volume read_slc(ByteView file, const std::string& name) {
    Cursor c(file, name);
    if (c.token("magic number") != "11111") throw InputError(name + ": not an SLC file (magic number is not 11111)");
    VolumeHeader vh;
    vh.format = "slc";
    for (int a = 0; a < 3; ++a) vh.dims[a] = c.integer("dimensions");
    const std::int64_t bits = c.integer("bits per voxel");
    if (bits != 8) throw InputError(name + ": " + std::to_string(bits) + " bits per voxel; only 8 is supported");
    for (int a = 0; a < 3; ++a) vh.spacing[a] = c.real("voxel size");
    c.integer("unit type");
    c.integer("data origin");
    c.integer("data modification");
    const std::int64_t compression = c.integer("compression type");
    if (compression != 0 && compression != 1) throw InputError(name + ": unknown SLC compression type " + std::to_string(compression));
    const std::size_t total = checked_payload_bytes(vh, name);
    const std::int64_t iw = c.integer("icon width"), ih = c.integer("icon height");
    if (iw < 0 || ih < 0 || iw > 65536 || ih > 65536) throw InputError(name + ": invalid icon size");
    c.expect_x("icon");
    c.take(static_cast<std::size_t>(3 * iw * ih), "icon");  // red, green, blue planes

    const std::size_t plane = static_cast<std::size_t>(vh.dims[0] * vh.dims[1]);
    Bytes payload(total);
    for (std::int64_t z = 0; z < vh.dims[2]; ++z) {
        std::byte* out = payload.data() + static_cast<std::size_t>(z) * plane;
        if (compression == 0) {
            const ByteView s = c.take(plane, "slice data");
            std::copy(s.begin(), s.end(), out);
        } else {
            const std::int64_t size = c.integer("compressed slice size");
            if (size < 0) throw InputError(name + ": negative compressed size of slice " + std::to_string(z));
            c.expect_x("compressed slice");
            decode_rle(c.take(static_cast<std::size_t>(size), "compressed slice"), out, plane, name, z);
        }
    }
    return make_volume(std::move(vh), std::move(payload), name);
}

Volume read_raw(ByteView file, const std::string& name, const RawLayout& layout) {
    VolumeHeader vh;
    vh.format = "raw";
    vh.dims = layout.dims;
    vh.type = layout.type;
    vh.spacing = layout.spacing;
    vh.big_endian = layout.big_endian;
    const std::size_t need = checked_payload_bytes(vh, name);
    if (layout.header_bytes > file.size()) throw InputError(name + ": --header-bytes is larger than the file");
    const std::size_t have = file.size() - layout.header_bytes;
    if (have != need)
        throw InputError(name + ": raw payload is " + std::to_string(have) + " bytes but --dims and --type describe " +
                         std::to_string(need) + " bytes");
    return make_volume(std::move(vh), Bytes(file.begin() + static_cast<std::ptrdiff_t>(layout.header_bytes), file.end()), name);
}

}  // namespace vistf::io
