// MINC 1: a netCDF classic file (CDF-1, or CDF-2 with 64-bit offsets), parsed here from its
// documented layout (NetCDF's "classic format specification"): all big-endian,
//   "CDF" version  numrecs  dim_list  gatt_list  var_list  then the variables' data,
// each list ABSENT (two zero words) or a tag (0x0A dims, 0x0C attributes, 0x0B variables), a
// count and its entries; names and values padded to four bytes. Only what MINC needs is
// kept: the variables' dimensions, attributes and data offset. Record variables (a
// dimension of length 0) are refused for the image: MINC 1 files do not use them for it.
#include <algorithm>
#include <cmath>
#include <optional>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/io/minc.hpp"
#include "engine/io/payload.hpp"
#include "engine/io/readers.hpp"
#include "engine/util/errors.hpp"

namespace vistf::io {

namespace {

enum NcType : std::uint32_t { nc_byte = 1, nc_char = 2, nc_short = 3, nc_int = 4, nc_float = 5, nc_double = 6 };

std::size_t nc_size(std::uint32_t t) { return t == nc_byte || t == nc_char ? 1 : t == nc_short ? 2 : t == nc_int || t == nc_float ? 4 : 8; }

struct NcAttribute {
    std::string name;
    std::uint32_t type = 0;
    std::string text;            ///< NC_CHAR
    std::vector<double> values;  ///< numeric types
};

struct NcVariable {
    std::string name;
    std::vector<std::uint32_t> dim_ids;
    std::vector<NcAttribute> attributes;
    std::uint32_t type = 0;
    std::uint64_t begin = 0;

    const NcAttribute* attribute(const std::string& n) const {
        for (const NcAttribute& a : attributes)
            if (a.name == n) return &a;
        return nullptr;
    }
};

struct NcDimension {
    std::string name;
    std::uint64_t length = 0;  ///< 0: the record dimension
};

class Reader {
public:
    Reader(ByteView b, const std::string& name) : b_(b), name_(name) {}

    std::uint32_t u32() {
        need(4);
        const auto v = load_swapped<std::uint32_t>(b_.data() + pos_);
        pos_ += 4;
        return v;
    }
    std::uint64_t u64() {
        need(8);
        const auto v = load_swapped<std::uint64_t>(b_.data() + pos_);
        pos_ += 8;
        return v;
    }
    /// A count of entries, each at least `min_entry` bytes: bounded by what is left.
    std::size_t count(std::size_t min_entry, const char* what) {
        const std::uint32_t n = u32();
        if (n > (b_.size() - pos_) / min_entry) throw InputError(name_ + ": netCDF header claims " + std::to_string(n) + " " + what + ", more than the file holds");
        return n;
    }
    std::string name() {
        const std::size_t n = count(1, "name bytes");
        std::string s(as_text(b_.subspan(pos_, n)));
        skip_padded(n);
        return s;
    }
    NcAttribute attribute() {
        NcAttribute a;
        a.name = name();
        a.type = u32();
        if (a.type < nc_byte || a.type > nc_double) throw InputError(name_ + ": netCDF attribute " + a.name + " has unknown type " + std::to_string(a.type));
        const std::size_t n = count(nc_size(a.type), "attribute values");
        const std::byte* p = b_.data() + pos_;
        if (a.type == nc_char) a.text.assign(reinterpret_cast<const char*>(p), n);
        for (std::size_t i = 0; a.type != nc_char && i < n; ++i) a.values.push_back(value(p, a.type, i));
        skip_padded(n * nc_size(a.type));
        return a;
    }
    std::vector<NcAttribute> attribute_list() {
        std::vector<NcAttribute> list;
        const std::uint32_t tag = u32();
        if (tag == 0) {
            if (u32() != 0) throw InputError(name_ + ": malformed netCDF attribute list");
            return list;
        }
        if (tag != 0x0C) throw InputError(name_ + ": malformed netCDF header (expected an attribute list)");
        const std::size_t n = count(12, "attributes");
        for (std::size_t i = 0; i < n; ++i) list.push_back(attribute());
        return list;
    }
    static double value(const std::byte* p, std::uint32_t type, std::size_t i) {
        switch (type) {
            case nc_byte: return static_cast<double>(static_cast<std::int8_t>(p[i]));
            case nc_short: return load_swapped<std::int16_t>(p + 2 * i);
            case nc_int: return load_swapped<std::int32_t>(p + 4 * i);
            case nc_float: return load_swapped<float>(p + 4 * i);
            case nc_double: return load_swapped<double>(p + 8 * i);
            default: return static_cast<double>(static_cast<unsigned char>(p[i]));
        }
    }

private:
    void need(std::size_t n) const {
        if (b_.size() - pos_ < n) throw InputError(name_ + ": netCDF header is truncated at byte " + std::to_string(pos_));
    }
    void skip_padded(std::size_t n) {
        const std::size_t padded = (n + 3) / 4 * 4;
        need(padded);
        pos_ += padded;
    }
    ByteView b_;
    const std::string& name_;
    std::size_t pos_ = 0;

public:
    std::size_t pos() const { return pos_; }
};

std::optional<ScalarType> minc_type(std::uint32_t nc, const NcVariable& v) {
    const NcAttribute* sign = v.attribute("signtype");
    // MINC's default: bytes unsigned, the other integers signed.
    const bool is_signed = sign && sign->type == nc_char ? sign->text.rfind("signed", 0) == 0 : nc != nc_byte;
    switch (nc) {
        case nc_byte: return is_signed ? ScalarType::i8 : ScalarType::u8;
        case nc_short: return is_signed ? ScalarType::i16 : ScalarType::u16;
        case nc_int: return is_signed ? ScalarType::i32 : ScalarType::u32;
        case nc_float: return ScalarType::f32;
        case nc_double: return ScalarType::f64;
        default: return std::nullopt;
    }
}

}  // namespace

Volume read_minc1(ByteView file, const std::string& name, std::int64_t frame) {
    if (file.size() < 4 || as_text(file.subspan(0, 3)) != "CDF" || (file[3] != std::byte{1} && file[3] != std::byte{2}))
        throw InputError(name + ": not a MINC 1 file (no netCDF classic \"CDF\\x01\" or \"CDF\\x02\" magic)");
    const bool offset64 = file[3] == std::byte{2};
    Reader r(file.subspan(4), name);
    r.u32();  // numrecs

    std::vector<NcDimension> dims;
    if (const std::uint32_t tag = r.u32(); tag == 0x0A) {
        const std::size_t n = r.count(8, "dimensions");
        for (std::size_t i = 0; i < n; ++i) {
            NcDimension d;
            d.name = r.name();
            d.length = r.u32();
            dims.push_back(std::move(d));
        }
    } else if (tag != 0 || r.u32() != 0) {
        throw InputError(name + ": malformed netCDF header (expected a dimension list)");
    }
    r.attribute_list();  // global attributes: not needed

    std::vector<NcVariable> vars;
    if (const std::uint32_t tag = r.u32(); tag == 0x0B) {
        const std::size_t n = r.count(24, "variables");
        for (std::size_t i = 0; i < n; ++i) {
            NcVariable v;
            v.name = r.name();
            const std::size_t nd = r.count(4, "variable dimensions");
            for (std::size_t k = 0; k < nd; ++k) {
                const std::uint32_t id = r.u32();
                if (id >= dims.size()) throw InputError(name + ": netCDF variable " + v.name + " names dimension " + std::to_string(id) + " of " + std::to_string(dims.size()));
                v.dim_ids.push_back(id);
            }
            v.attributes = r.attribute_list();
            v.type = r.u32();
            if (v.type < nc_byte || v.type > nc_double) throw InputError(name + ": netCDF variable " + v.name + " has unknown type " + std::to_string(v.type));
            r.u32();  // vsize: recomputed from the dimensions
            v.begin = offset64 ? r.u64() : r.u32();
            vars.push_back(std::move(v));
        }
    } else if (tag != 0 || r.u32() != 0) {
        throw InputError(name + ": malformed netCDF header (expected a variable list)");
    }
    auto find = [&](const std::string& n) -> const NcVariable* {
        for (const NcVariable& v : vars)
            if (v.name == n) return &v;
        return nullptr;
    };
    // A variable's data: its offset and element count, checked against the file.
    auto extent = [&](const NcVariable& v) {
        std::uint64_t count = 1;
        for (std::uint32_t id : v.dim_ids) {
            if (dims[id].length == 0) throw InputError(name + ": netCDF record variable " + v.name + " is not supported");
            if (count > (std::uint64_t{1} << 48) / dims[id].length) throw InputError(name + ": variable " + v.name + " is absurdly large");
            count *= dims[id].length;
        }
        const std::uint64_t bytes = count * nc_size(v.type);
        if (v.begin > file.size() || bytes > file.size() - v.begin)
            throw InputError(name + ": the data of " + v.name + " is truncated (" + std::to_string(bytes) + " bytes at offset " + std::to_string(v.begin) + ", file has " +
                             std::to_string(file.size()) + ")");
        return count;
    };
    auto values = [&](const NcVariable& v) {
        const std::uint64_t count = extent(v);
        std::vector<double> out(count);
        for (std::uint64_t i = 0; i < count; ++i) out[i] = Reader::value(file.data() + v.begin, v.type, i);
        return out;
    };
    auto dim_names = [&](const NcVariable& v) {
        std::vector<std::string> out;
        for (std::uint32_t id : v.dim_ids) out.push_back(dims[id].name);
        return out;
    };

    const NcVariable* image = find("image");
    if (!image) throw InputError(name + ": not a MINC file (no \"image\" variable)");
    const auto type = minc_type(image->type, *image);
    if (!type) throw InputError(name + ": the image variable holds characters, not numbers");
    MincImage m;
    m.type = *type;
    m.big_endian = true;
    for (std::uint32_t id : image->dim_ids) {
        MincDimension d;
        d.name = dims[id].name;
        d.length = static_cast<std::int64_t>(std::min<std::uint64_t>(dims[id].length, std::uint64_t{1} << 40));
        if (const NcVariable* dv = find(d.name)) {
            auto scalar = [&](const char* a) -> std::optional<double> {
                const NcAttribute* at = dv->attribute(a);
                if (!at || at->values.empty()) return std::nullopt;
                if (!std::isfinite(at->values[0])) throw InputError(name + ": " + d.name + ":" + a + " is not finite");
                return at->values[0];
            };
            d.step = scalar("step");
            d.start = scalar("start");
            if (const NcAttribute* c = dv->attribute("direction_cosines"); c && c->values.size() == 3) d.direction_cosines = {{c->values[0], c->values[1], c->values[2]}};
            if (const NcAttribute* s = dv->attribute("spacing"); s && s->type == nc_char) d.irregular = s->text.rfind("irregular", 0) == 0;
        }
        m.dims.push_back(std::move(d));
    }
    const std::int64_t frames = minc_frames(m.dims, name);
    {
        std::vector<std::string> unused;
        check_frame(frame, frames, name, unused);
    }
    const std::uint64_t count = extent(*image);
    const std::uint64_t per_frame = count / static_cast<std::uint64_t>(frames), elem = nc_size(image->type);
    if (per_frame * elem > max_volume_bytes()) throw InputError(name + ": the image needs " + format_bytes(static_cast<double>(per_frame * elem)) + ", more than memory allows");
    const std::uint64_t start = image->begin + static_cast<std::uint64_t>(frame) * per_frame * elem;
    m.data.assign(file.begin() + static_cast<std::ptrdiff_t>(start), file.begin() + static_cast<std::ptrdiff_t>(start + per_frame * elem));

    if (const NcAttribute* vr = image->attribute("valid_range"); vr && vr->values.size() == 2) {
        m.valid_range = {{std::min(vr->values[0], vr->values[1]), std::max(vr->values[0], vr->values[1])}};
    } else if (const NcAttribute* lo = image->attribute("valid_min"), *hi = image->attribute("valid_max"); lo && hi && !lo->values.empty() && !hi->values.empty()) {
        m.valid_range = {{lo->values[0], hi->values[0]}};
    }
    const NcVariable* vmin = find("image-min");
    const NcVariable* vmax = find("image-max");
    if (vmin && vmax) {
        m.has_min_max = true;
        m.min_dims = dim_names(*vmin);
        m.max_dims = dim_names(*vmax);
        m.image_min = values(*vmin);
        m.image_max = values(*vmax);
    }
    return minc_volume(std::move(m), frame, "minc1", name);
}

}  // namespace vistf::io
