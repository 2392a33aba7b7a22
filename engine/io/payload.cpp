#include "engine/io/payload.hpp"

#include <cmath>
#include <cstring>
#include <cstdint>
#include <limits>
#include <unistd.h>

#include "engine/util/errors.hpp"
#include "engine/volume/no_data.hpp"

namespace vistf::io {

namespace {

std::size_t physical_memory() {
    const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
    return pages > 0 && page > 0 ? static_cast<std::size_t>(pages) * static_cast<std::size_t>(page) : std::size_t{1} << 34;
}

std::size_t g_max_bytes = 0;  // 0: physical memory

// Picks the narrowest integer type that holds [lo, hi], or f32 when none does.
ScalarType integral_type_for(double lo, double hi) {
    for (ScalarType t : {ScalarType::u8, ScalarType::i8, ScalarType::u16, ScalarType::i16, ScalarType::u32, ScalarType::i32})
        if (lo >= scalar_lowest(t) && hi <= scalar_highest(t)) return t;
    return ScalarType::f32;
}

template <class Out, class In>
void rescale_into(const In* in, std::size_t n, double slope, double inter, std::byte* out_bytes) {
    Out* out = reinterpret_cast<Out*>(out_bytes);
    for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<Out>(static_cast<double>(in[i]) * slope + inter);
}

Volume apply_rescale(Volume v, double slope, double inter) {
    const ValueRange r = value_range(v);
    const double a = r.min * slope + inter, b = r.max * slope + inter;
    const double lo = std::min(a, b), hi = std::max(a, b);
    const bool integral = slope == std::floor(slope) && inter == std::floor(inter) && !is_float(v.type);
    const ScalarType out_type = integral ? integral_type_for(lo, hi) : ScalarType::f32;
    std::vector<std::byte> out(v.voxel_count() * scalar_size(out_type));
    visit_voxels(v, [&](const auto* p, std::size_t n) {
        switch (out_type) {
            case ScalarType::u8: rescale_into<std::uint8_t>(p, n, slope, inter, out.data()); break;
            case ScalarType::i8: rescale_into<std::int8_t>(p, n, slope, inter, out.data()); break;
            case ScalarType::u16: rescale_into<std::uint16_t>(p, n, slope, inter, out.data()); break;
            case ScalarType::i16: rescale_into<std::int16_t>(p, n, slope, inter, out.data()); break;
            case ScalarType::u32: rescale_into<std::uint32_t>(p, n, slope, inter, out.data()); break;
            case ScalarType::i32: rescale_into<std::int32_t>(p, n, slope, inter, out.data()); break;
            default: rescale_into<float>(p, n, slope, inter, out.data()); break;
        }
    });
    v.type = out_type;
    v.data = std::move(out);
    return v;
}

}  // namespace

std::size_t max_volume_bytes() { return g_max_bytes ? g_max_bytes : physical_memory(); }
void set_max_volume_bytes(std::size_t bytes) { g_max_bytes = bytes; }

std::string format_bytes(double bytes) {
    const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
    int u = 0;
    while (bytes >= 1024 && u < 6) { bytes /= 1024; ++u; }
    char buf[64];
    std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.1f %s", bytes, units[u]);
    return buf;
}

bool store_scalar(double v, ScalarType t, std::byte* out) {
    if (std::isnan(v)) return false;
    if (!is_float(t) && (std::trunc(v) < scalar_lowest(t) || std::trunc(v) > scalar_highest(t))) return false;
    auto put = [out](auto x) { std::memcpy(out, &x, sizeof x); };
    switch (t) {
        case ScalarType::u8: put(static_cast<std::uint8_t>(v)); break;
        case ScalarType::i8: put(static_cast<std::int8_t>(v)); break;
        case ScalarType::u16: put(static_cast<std::uint16_t>(v)); break;
        case ScalarType::i16: put(static_cast<std::int16_t>(v)); break;
        case ScalarType::u32: put(static_cast<std::uint32_t>(v)); break;
        case ScalarType::i32: put(static_cast<std::int32_t>(v)); break;
        case ScalarType::f32:
            if (std::fabs(v) > std::numeric_limits<float>::max() && std::isfinite(v)) return false;
            put(static_cast<float>(v));
            break;
        case ScalarType::f64: put(v); break;
    }
    return true;
}

std::size_t checked_payload_bytes(const VolumeHeader& h, const std::string& name) {
    for (int i = 0; i < 3; ++i)
        if (h.dims[i] < 1)
            throw InputError(name + ": invalid dimensions " + std::to_string(h.dims[0]) + " x " + std::to_string(h.dims[1]) +
                             " x " + std::to_string(h.dims[2]) + " (each must be at least 1)");
    // Product in long double first: it cannot overflow where size_t would.
    const long double bytes = static_cast<long double>(h.dims[0]) * h.dims[1] * h.dims[2] * scalar_size(h.type);
    const std::string dims_text = std::to_string(h.dims[0]) + " x " + std::to_string(h.dims[1]) + " x " +
                                  std::to_string(h.dims[2]) + " " + std::string(scalar_name(h.type));
    if (bytes > static_cast<long double>(max_volume_bytes()))
        throw InputError(name + ": dimensions " + dims_text + " need " + format_bytes(static_cast<double>(bytes)) +
                         ", more than the " + format_bytes(static_cast<double>(max_volume_bytes())) + " of memory available");
    return static_cast<std::size_t>(bytes);
}

void check_frame(std::int64_t frame, std::int64_t frames, const std::string& name, std::vector<std::string>& warnings) {
    if (frame < 0 || frame >= frames)
        throw InvalidParameter("frame", frame, frames == 1 ? "0 (" + name + " holds one volume)" : "0.." + std::to_string(frames - 1) + " (" + name + " holds " + std::to_string(frames) + ")");
    if (frames > 1 && frame == 0) warnings.push_back(name + ": has " + std::to_string(frames) + " volumes (4-D); using the first (--frame picks another)");
}

std::size_t checked_frames_bytes(const VolumeHeader& h, std::int64_t frames, const std::string& name) {
    const std::size_t one = checked_payload_bytes(h, name);
    if (static_cast<long double>(one) * static_cast<long double>(frames) > static_cast<long double>(max_volume_bytes()))
        throw InputError(name + ": its " + std::to_string(frames) + " volumes need " + format_bytes(static_cast<double>(one) * static_cast<double>(frames)) +
                         ", more than the " + format_bytes(static_cast<double>(max_volume_bytes())) + " of memory available");
    return one * static_cast<std::size_t>(frames);
}

Bytes take_frame(const Bytes& all, const std::array<std::int64_t, 4>& s, int axis, std::int64_t frame, std::size_t elem, const std::string& name) {
    const std::size_t n = static_cast<std::size_t>(s[0] * s[1] * s[2] * s[3]);
    if (all.size() < n * elem)
        throw InputError(name + ": voxel data is truncated: " + std::to_string(all.size()) + " bytes, expected " + std::to_string(n * elem) + " for its " +
                         std::to_string(s[static_cast<std::size_t>(axis)]) + " volumes");
    std::array<std::size_t, 4> stride{};
    std::size_t acc = 1;
    for (int a = 0; a < 4; ++a) {
        stride[static_cast<std::size_t>(a)] = acc;
        acc *= static_cast<std::size_t>(s[static_cast<std::size_t>(a)]);
    }
    std::array<int, 3> keep{};
    for (int a = 0, k = 0; a < 4; ++a)
        if (a != axis) keep[static_cast<std::size_t>(k++)] = a;
    const std::size_t base = static_cast<std::size_t>(frame) * stride[static_cast<std::size_t>(axis)];
    const auto size = [&](int k) { return static_cast<std::size_t>(s[static_cast<std::size_t>(keep[static_cast<std::size_t>(k)])]); };
    const auto step = [&](int k) { return stride[static_cast<std::size_t>(keep[static_cast<std::size_t>(k)])]; };
    Bytes out(size(0) * size(1) * size(2) * elem);
    std::size_t o = 0;
    for (std::size_t k = 0; k < size(2); ++k)
        for (std::size_t j = 0; j < size(1); ++j)
            for (std::size_t i = 0; i < size(0); ++i, o += elem)
                std::memcpy(&out[o], &all[(base + i * step(0) + j * step(1) + k * step(2)) * elem], elem);
    return out;
}

void sanitize_spacing(VolumeHeader& h, const std::string& name) {
    for (int i = 0; i < 3; ++i) {
        if (!(std::isfinite(h.spacing[i]) && h.spacing[i] > 0)) {
            h.warnings.push_back(name + ": spacing along axis " + std::to_string(i) + " is " + std::to_string(h.spacing[i]) +
                                 "; using 1");
            h.spacing[i] = 1;
        }
    }
}

Volume make_volume(VolumeHeader h, Bytes payload, const std::string& name) {
    const std::size_t need = checked_payload_bytes(h, name);
    if (payload.size() < need)
        throw InputError(name + ": voxel data is truncated: " + std::to_string(payload.size()) + " bytes, expected " +
                         std::to_string(need));
    payload.resize(need);
    if (h.big_endian) swap_bytes(payload, scalar_size(h.type));
    sanitize_spacing(h, name);

    Volume v;
    for (int i = 0; i < 3; ++i) v.dims[i] = static_cast<std::size_t>(h.dims[i]);
    v.spacing = h.spacing;
    v.type = h.type;
    v.data = std::move(payload);
    v.source = name;
    v.format = h.format;
    v.patient_axes = h.patient_axes;
    if (h.patient_axes) v.origin = h.origin;
    v.warnings = std::move(h.warnings);

    if (!std::isfinite(h.slope) || !std::isfinite(h.intercept))
        throw InputError(name + ": rescale slope/intercept is not finite");
    if (h.slope != 0 && (h.slope != 1 || h.intercept != 0)) v = apply_rescale(std::move(v), h.slope, h.intercept);
    // NaN and infinite voxels are "no data" (no_data.hpp), unless nothing else is left.
    if (const std::size_t bad = count_no_data(v)) {
        if (bad == v.voxel_count()) throw InputError(name + ": every voxel is NaN or infinite: there is no data to show");
        v.warnings.push_back(name + ": " + std::to_string(bad) + " voxels are NaN or infinite: treated as no data (transparent, left out of statistics, histograms and features)");
    }
    return v;
}

}  // namespace vistf::io
