#include "engine/render/render_inputs.hpp"

#include "engine/util/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "engine/util/errors.hpp"
#include "engine/volume/no_data.hpp"

namespace vistf {

namespace {

// Slabs of z, one per hardware thread; at most 8, since this is memory-bound beyond.
constexpr unsigned kMaxSlabThreads = 8;

// Central differences in data units per mm; one-sided at the border and next to voxels
// without data (mask, may be null), whose own gradient is zero (no_data.hpp).
std::array<float, 3> gradient_at(const std::vector<float>& f, const std::uint8_t* mask, const std::array<std::size_t, 3>& d, const Vec3& sp,
                                 std::size_t x, std::size_t y, std::size_t z) {
    const std::size_t c[3] = {x, y, z};
    const std::size_t stride[3] = {1, d[0], d[0] * d[1]};
    const std::size_t i = x + d[0] * (y + d[1] * z);
    std::array<float, 3> g{};
    if (mask && mask[i]) return g;
    for (int a = 0; a < 3; ++a) {
        if (d[a] < 2) continue;
        const bool has_lo = c[a] > 0 && !(mask && mask[i - stride[a]]), has_hi = c[a] + 1 < d[a] && !(mask && mask[i + stride[a]]);
        if (!has_lo && !has_hi) continue;
        const std::size_t lo = has_lo ? i - stride[a] : i, hi = has_hi ? i + stride[a] : i;
        const double dist = (static_cast<double>((has_hi ? 1 : 0) + (has_lo ? 1 : 0))) * sp[a];
        g[a] = static_cast<float>((f[hi] - f[lo]) / dist);
    }
    return g;
}

std::vector<float> gradient_magnitudes(const Volume& v, const std::vector<float>& f, const std::uint8_t* mask) {
    std::vector<float> m(v.voxel_count());
    parallel_ranges(v.dims[2], [&](std::size_t z0, std::size_t z1) {
        for (std::size_t z = z0; z < z1; ++z)
            for (std::size_t y = 0; y < v.dims[1]; ++y)
                for (std::size_t x = 0; x < v.dims[0]; ++x) {
                    const auto g = gradient_at(f, mask, v.dims, v.spacing, x, y, z);
                    m[v.index(x, y, z)] = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
                }
    }, kMaxSlabThreads);
    return m;
}

// The magnitudes of the voxels with data, for their percentile.
std::vector<float> with_data(std::vector<float> m, const std::vector<std::uint8_t>& mask) {
    if (mask.empty()) return m;
    std::size_t k = 0;
    for (std::size_t i = 0; i < m.size(); ++i)
        if (!mask[i]) m[k++] = m[i];
    m.resize(k);
    return m;
}

double percentile_999(std::vector<float> m) {
    if (m.empty()) return 1;
    const std::size_t k = std::min(m.size() - 1, static_cast<std::size_t>(0.999 * static_cast<double>(m.size())));
    std::nth_element(m.begin(), m.begin() + static_cast<std::ptrdiff_t>(k), m.end());
    return m[k] > 0 ? m[k] : 1.0;
}

std::uint32_t level_at(const VolumeRenderData& r, std::size_t i) {
    return vistf::level_at(r.levels, r.encoding.texel, i);
}

// Min/max of levels and gradient over each block's footprint: voxels [b*B, b*B + B] per
// axis (one voxel beyond the block, which trilinear samples inside the block also read).
void build_blocks(VolumeRenderData& r) {
    const std::uint32_t B = VolumeRenderData::block;
    for (int a = 0; a < 3; ++a) r.blocks[a] = (r.dims[a] + B - 1) / B;
    const std::size_t nb = std::size_t{r.blocks[0]} * r.blocks[1] * r.blocks[2];
    r.block_min.assign(nb, 0xffff);
    r.block_max.assign(nb, 0);
    r.block_gradient_max.assign(nb, 0);
    for (std::uint32_t bz = 0; bz < r.blocks[2]; ++bz)
        for (std::uint32_t by = 0; by < r.blocks[1]; ++by)
            for (std::uint32_t bx = 0; bx < r.blocks[0]; ++bx) {
                const std::size_t b = bx + r.blocks[0] * (by + std::size_t{r.blocks[1]} * bz);
                std::uint32_t lo = 0xffff, hi = 0, g = 0;
                for (std::uint32_t z = bz * B; z <= std::min(bz * B + B, r.dims[2] - 1); ++z)
                    for (std::uint32_t y = by * B; y <= std::min(by * B + B, r.dims[1] - 1); ++y)
                        for (std::uint32_t x = bx * B; x <= std::min(bx * B + B, r.dims[0] - 1); ++x) {
                            const std::size_t i = x + std::size_t{r.dims[0]} * (y + std::size_t{r.dims[1]} * z);
                            const std::uint32_t q = level_at(r, i);
                            lo = std::min(lo, q);
                            hi = std::max(hi, q);
                            g = std::max<std::uint32_t>(g, r.gradient[4 * i + 3]);
                        }
                r.block_min[b] = static_cast<std::uint16_t>(lo);
                r.block_max[b] = static_cast<std::uint16_t>(hi);
                r.block_gradient_max[b] = static_cast<std::uint8_t>(g);
            }
}

}  // namespace

double robust_gradient_max(const Volume& v) {
    const std::vector<std::uint8_t> mask = no_data_mask(v);
    return percentile_999(with_data(gradient_magnitudes(v, filled_values(v, mask), mask.empty() ? nullptr : mask.data()), mask));
}

void validate(const RenderSettings& s) {
    for (const std::uint32_t side : {s.width, s.height})
        if (side < 1 || side > 16384) throw InvalidParameter("size", side, "1..16384 pixels a side");
    if (!(s.step >= 0.01 && s.step <= 16)) throw InvalidParameter("step", s.step, "[0.01, 16] voxels");
    if (!(s.exposure == 0 || (s.exposure >= 1e-6 && s.exposure <= 64))) throw InvalidParameter("exposure", s.exposure, "auto (0) or [1e-6, 64]");
}

VolumeRenderData prepare_volume(const Volume& v, std::optional<double> gradient_max) {
    for (int a = 0; a < 3; ++a)
        if (v.dims[a] == 0 || v.dims[a] > 65535) throw InputError(v.source + ": cannot render a volume with " + std::to_string(v.dims[a]) + " voxels along an axis");
    VolumeRenderData r;
    for (int a = 0; a < 3; ++a) {
        r.dims[a] = static_cast<std::uint32_t>(v.dims[a]);
        r.spacing[a] = v.spacing[a];
        r.extent[a] = v.spacing[a] * static_cast<double>(v.dims[a]);
    }
    r.range = value_range(v);
    r.encoding = choose_texture_encoding(v, r.range);
    r.no_data = no_data_mask(v);
    const std::uint8_t* mask = r.no_data.empty() ? nullptr : r.no_data.data();
    const std::vector<float> f = filled_values(v, r.no_data);
    if (mask) {  // the texels of the filled values (no_data.hpp); only float volumes have holes
        r.no_data_voxels = static_cast<std::size_t>(std::count(r.no_data.begin(), r.no_data.end(), std::uint8_t{1}));
        Volume filled;
        filled.dims = v.dims;
        filled.type = ScalarType::f32;
        filled.data.resize(f.size() * sizeof(float));
        std::memcpy(filled.data.data(), f.data(), filled.data.size());
        r.levels = encode_texels(filled, r.encoding);
    } else {
        r.levels = encode_texels(v, r.encoding);
    }
    const std::vector<float> mags = gradient_magnitudes(v, f, mask);
    r.gradient_max = gradient_max ? *gradient_max : percentile_999(with_data(mags, r.no_data));
    if (!(r.gradient_max > 0)) r.gradient_max = 1;
    r.gradient.resize(4 * v.voxel_count());
    const float inv_max = static_cast<float>(1.0 / r.gradient_max);
    parallel_ranges(v.dims[2], [&](std::size_t z0, std::size_t z1) {
        for (std::size_t z = z0; z < z1; ++z)
            for (std::size_t y = 0; y < v.dims[1]; ++y)
                for (std::size_t x = 0; x < v.dims[0]; ++x) {
                    const std::size_t i = v.index(x, y, z);
                    const auto g = gradient_at(f, mask, v.dims, v.spacing, x, y, z);
                    const float m = mags[i];
                    std::uint8_t* out = &r.gradient[4 * i];
                    for (int a = 0; a < 3; ++a) {
                        const float n = m > 0 ? -g[a] / m : 0.0f;  // normal points towards lower values
                        out[a] = static_cast<std::uint8_t>(std::lround((n * 0.5f + 0.5f) * 255.0f));
                    }
                    out[3] = static_cast<std::uint8_t>(std::lround(std::min(1.0f, m * inv_max) * 255.0f));
                }
    }, kMaxSlabThreads);
    build_blocks(r);
    return r;
}

TransferFunction pin_domains(TransferFunction tf, const VolumeRenderData& vol) {
    if (!tf.intensity_domain) tf.intensity_domain = std::array<double, 2>{vol.range.min, vol.range.max};
    tf.gradient_max = vol.gradient_max;
    return tf;
}

TfRenderData prepare_tf(const TransferFunction& tf, const VolumeRenderData& vol, double step) {
    if (tf.gradient_unit != TransferFunction::GradientUnit::mm)
        throw std::invalid_argument("prepare_tf: the TF's gradient axis is per mean voxel spacing; convert it with gradient_in_mm first");
    if (tf.rgba.size() != tf.bin_count()) throw UsageError("transfer function has " + std::to_string(tf.rgba.size()) + " entries for " + std::to_string(tf.bin_count()) + " bins");
    TfRenderData t;
    t.intensity_bins = tf.intensity_bins;
    t.gradient_bins = tf.gradient_bins;
    t.step = step;
    t.table.reserve(4 * tf.rgba.size());
    // The step is in reference lengths (the smallest spacing); an opacity given per another
    // length (a TF from another tool: per mm) is corrected by the ratio.
    const double exponent = tf.opacity_unit_mm ? step * vol.min_spacing() / *tf.opacity_unit_mm : step;
    for (const auto& c : tf.rgba) {
        t.table.insert(t.table.end(), c.begin(), c.begin() + 3);
        t.table.push_back(c[3] > 0 ? static_cast<float>(1.0 - std::pow(1.0 - c[3], exponent)) : 0.0f);
    }
    t.intensity_domain = tf.intensity_domain ? *tf.intensity_domain : std::array<double, 2>{vol.range.min, vol.range.max};
    const double span = t.intensity_domain[1] - t.intensity_domain[0];
    // texel (0..1) -> level -> data value -> normalised intensity over the domain
    const double value_per_texel = vol.encoding.max_level * vol.encoding.step;
    t.map_scale = span > 0 ? static_cast<float>(value_per_texel / span) : 0.0f;
    t.map_offset = span > 0 ? static_cast<float>((vol.encoding.offset - t.intensity_domain[0]) / span) : 0.0f;

    // A block is visible if any bin its footprint can reach is not transparent. The bin
    // range is widened by one on each side against float rounding at bin edges.
    const std::size_t nb = vol.block_min.size();
    t.occupancy.assign(nb, 0);
    auto bin_of = [&](double texel) {
        const double x = std::clamp(t.map_scale * texel + t.map_offset, 0.0, 1.0);
        return std::min<std::int64_t>(t.intensity_bins - 1, static_cast<std::int64_t>(x * t.intensity_bins));
    };
    std::vector<std::uint8_t> gradient_row_opaque(std::size_t{t.intensity_bins} * t.gradient_bins);
    for (std::size_t i = 0; i < gradient_row_opaque.size(); ++i) gradient_row_opaque[i] = t.table[4 * i + 3] > 0;
    const double ml = vol.encoding.max_level;
    for (std::size_t b = 0; b < nb; ++b) {
        const std::int64_t i0 = std::max<std::int64_t>(0, bin_of(vol.block_min[b] / ml) - 1);
        const std::int64_t i1 = std::min<std::int64_t>(t.intensity_bins - 1, bin_of(vol.block_max[b] / ml) + 1);
        const std::int64_t g1 = std::min<std::int64_t>(t.gradient_bins - 1,
                                                       static_cast<std::int64_t>(vol.block_gradient_max[b] / 255.0 * t.gradient_bins) + 1);
        bool any = false;
        for (std::int64_t g = 0; g <= g1 && !any; ++g)
            for (std::int64_t i = i0; i <= i1 && !any; ++i) any = gradient_row_opaque[static_cast<std::size_t>(i + t.intensity_bins * g)];
        t.occupancy[b] = any;
    }
    return t;
}

RenderHooks hooks_of(const VolumeRenderData& vol) {
    return {vol.labels ? &*vol.labels : nullptr, vol.opacity_multiplier ? &*vol.opacity_multiplier : nullptr};
}

RenderParams make_render_params(const Camera& cam, const RenderSettings& s, const VolumeRenderData& vol, const TfRenderData& tf) {
    return make_render_params(cam, s, vol, tf, hooks_of(vol));
}

RenderParams make_render_params(const Camera& cam, const RenderSettings& s, const VolumeRenderData& vol, const TfRenderData& tf, const RenderHooks& hooks) {
    if (tf.step != s.step) throw std::invalid_argument("make_render_params: the TF was prepared for another step");
    RenderParams p{};
    auto put = [](float* dst, const Vec3& v) {
        for (int a = 0; a < 3; ++a) dst[a] = static_cast<float>(v[a]);
    };
    const double ref = vol.min_spacing();
    put(p.eye, cam.eye);
    p.orthographic = cam.orthographic ? 1.0f : 0.0f;
    put(p.forward, cam.forward);
    p.half_height = static_cast<float>(cam.half_extent);
    put(p.right, cam.right);
    p.aspect = static_cast<float>(static_cast<double>(s.width) / s.height);
    put(p.up, cam.up);
    p.step = static_cast<float>(s.step * ref);
    put(p.extent, vol.extent);
    p.opacity_exponent = static_cast<float>(s.step);  // applied in TfRenderData::table
    put(p.spacing, vol.spacing);
    p.termination_opacity = static_cast<float>(s.early_termination);
    for (int a = 0; a < 3; ++a) p.dims[a] = vol.dims[a];
    p.block_size = VolumeRenderData::block;
    std::uint32_t flags = 0;
    if (s.jitter) flags |= flag_jitter;
    if (s.shading) flags |= flag_shading | flag_gradient;
    if (tf.gradient_bins > 1) flags |= flag_gradient;
    if (hooks.labels) flags |= (hooks.labels->replace ? flag_labels_replace : flag_labels_modulate) | (hooks.labels->smooth ? flag_labels_smooth : 0u);
    if (hooks.opacity_multiplier) flags |= flag_multiplier;
    if (!vol.no_data.empty()) flags |= flag_no_data;
    // Label replacement ignores the TF, so TF-based occupancy would be wrong: no skipping then.
    if (s.skipping && !(flags & flag_labels_replace)) flags |= flag_skipping;
    p.image[0] = s.width;
    p.image[1] = s.height;
    p.seed = s.seed;
    p.flags = flags;
    p.intensity_bins = tf.intensity_bins;
    p.gradient_bins = tf.gradient_bins;
    p.label_count = hooks.labels ? static_cast<std::uint32_t>(hooks.labels->rgba.size()) : 0;
    for (int a = 0; a < 3; ++a) p.blocks[a] = vol.blocks[a];
    // The shaders map raw levels (texel x max level): fold the 1 / max level in here.
    p.level_scale = static_cast<float>(static_cast<double>(tf.map_scale) / vol.encoding.max_level);
    p.level_offset = tf.map_offset;
    p.shade_threshold = static_cast<float>(s.shading_threshold);
    p.shininess = static_cast<float>(s.shininess);
    p.ambient = static_cast<float>(s.ambient);
    p.diffuse = static_cast<float>(s.diffuse);
    p.specular = static_cast<float>(s.specular);
    for (int k = 0; k < 4; ++k) p.background[k] = s.background[k];
    for (int a = 0; a < 3; ++a) {
        p.inv_spacing[a] = static_cast<float>(1.0 / vol.spacing[a]);
        // As safe_inverse of the float direction, but correctly rounded.
        const double d = static_cast<double>(p.forward[a]);
        p.inv_dir[a] = std::fabs(d) > 1e-12 ? static_cast<float>(1.0 / d) : 1e12f;
    }
    return p;
}

std::vector<std::uint8_t> RgbaImage::to_rgba8() const {
    std::vector<std::uint8_t> out(rgba.size());
    for (std::size_t i = 0; i < rgba.size(); ++i) out[i] = static_cast<std::uint8_t>(std::lround(std::clamp(rgba[i], 0.0f, 1.0f) * 255.0f));
    return out;
}

}  // namespace vistf
