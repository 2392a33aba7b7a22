#include "compute/rules/attributes.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <shaders/spirv.hpp>

#include "compute/preprocess/neighbourhood.hpp"
#include "engine/gpu/buffer.hpp"
#include "engine/gpu/compute_pipeline.hpp"
#include "engine/gpu/slabs.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/parallel.hpp"
#include "engine/util/text.hpp"

namespace vistf {

namespace {

// The 13 lines through a voxel: one direction of each opposite pair of the 26-neighbourhood.
constexpr int kLines[13][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}, {1, -1, 0}, {1, 0, 1}, {1, 0, -1},
                               {0, 1, 1}, {0, 1, -1}, {1, 1, 1}, {1, 1, -1}, {1, -1, 1}, {1, -1, -1}};

// Mirrors shaders/rule_attributes.comp operation for operation, so both round alike.
std::array<float, kRuleAttributeCount> attributes_at(const VoxelGrid& g, int x, int y, int z, const std::array<int, 3>& radius, int steps, float tolerance,
                                                     bool want_std, bool want_size) {
    std::array<float, kRuleAttributeCount> a{};
    const float c = g.at(x, y, z);
    a[0] = c;
    a[1] = std::sqrt(central_differences(g, x, y, z).g2);
    if (want_std) a[2] = window_statistics(g, x, y, z, radius, c, false, [](float) {}).sd;
    if (want_size) {
        float shortest = 3.0e38f;
        for (const auto& d : kLines) {
            const float lx = static_cast<float>(d[0]) * g.hx, ly = static_cast<float>(d[1]) * g.hy, lz = static_cast<float>(d[2]) * g.hz;
            const float length = std::sqrt(lx * lx + ly * ly + lz * lz);
            int run = 1;
            for (int sign = -1; sign <= 1; sign += 2)
                for (int s = 1; s <= steps; ++s) {
                    const int px = x + sign * s * d[0], py = y + sign * s * d[1], pz = z + sign * s * d[2];
                    if (px < 0 || py < 0 || pz < 0 || px >= g.nx || py >= g.ny || pz >= g.nz) break;
                    if (std::abs(g.at(px, py, pz) - c) > tolerance) break;
                    ++run;
                }
            shortest = std::min(shortest, static_cast<float>(run) * length);
        }
        a[3] = shortest;
    }
    return a;
}

bool wants(const AttributeParams& p, RuleAttribute a) { return std::find(p.attributes.begin(), p.attributes.end(), a) != p.attributes.end(); }

float tolerance_of(const Volume& v, const AttributeParams& p) {
    const ValueRange r = value_range(v);
    return static_cast<float>(p.size_tolerance * (r.max - r.min));
}

AttributeVolume empty_attributes(const Volume& v, const std::vector<float>& values, const AttributeParams& p) {
    validate(p);
    if (values.size() != v.voxel_count()) throw std::invalid_argument("rule attributes: values do not match the volume");
    if (v.voxel_count() > 0xffffffffull) throw InputError(v.source + ": volumes over 2^32 voxels are not supported");
    AttributeVolume a;
    a.dims = v.dims;
    a.columns = static_cast<int>(p.attributes.size());
    a.values.resize(v.voxel_count() * p.attributes.size());
    return a;
}

}  // namespace

AttributeVolume rule_attributes_reference(const Volume& v, const std::vector<float>& values, const AttributeParams& p,
                                          const std::vector<std::uint8_t>* size_where) {
    AttributeVolume out = empty_attributes(v, values, p);
    const VoxelGrid g{static_cast<int>(v.dims[0]), static_cast<int>(v.dims[1]), static_cast<int>(v.dims[2]), static_cast<float>(v.spacing[0]),
                      static_cast<float>(v.spacing[1]), static_cast<float>(v.spacing[2]), values.data()};
    const std::array<int, 3> radius{p.std_window[0] / 2, p.std_window[1] / 2, p.std_window[2] / 2};
    const float tol = tolerance_of(v, p);
    const bool want_std = wants(p, RuleAttribute::std_dev), want_size = wants(p, RuleAttribute::size);
    const std::size_t cols = p.attributes.size();
    parallel_ranges(v.voxel_count(), [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            const auto x = static_cast<int>(i % v.dims[0]), y = static_cast<int>((i / v.dims[0]) % v.dims[1]), z = static_cast<int>(i / (v.dims[0] * v.dims[1]));
            const bool size_here = want_size && (!size_where || size_where->empty() || (*size_where)[i]);
            const auto a = attributes_at(g, x, y, z, radius, p.size_steps, tol, want_std, size_here);
            for (std::size_t c = 0; c < cols; ++c) out.values[i * cols + c] = a[static_cast<int>(p.attributes[c])];
        }
    });
    return out;
}

namespace {

struct Push {
    std::uint32_t dims[4];   // nx, ny, nz, lo (first stored slice)
    std::uint32_t run[4];    // voxel count of the slab, first voxel of this dispatch, columns, z0
    float spacing[4];        // hx, hy, hz, size tolerance
    std::uint32_t window[4]; // std radii x, y, z; size steps
    std::uint32_t order[4];  // attribute per column
};
static_assert(sizeof(Push) == 80);

constexpr std::uint32_t kGroup = 64;

}  // namespace

std::vector<std::uint32_t> voxel_bits(const std::vector<std::uint8_t>* mask, std::size_t first, std::size_t count) {
    std::vector<std::uint32_t> bits((count + 31) / 32, 0xffffffffu);
    if (!mask || mask->empty()) return bits;
    std::fill(bits.begin(), bits.end(), 0u);
    for (std::size_t r = 0; r < count; ++r)
        if ((*mask)[first + r]) bits[r / 32] |= 1u << (r % 32);
    return bits;
}

AttributeVolume rule_attributes_gpu(const gpu::Context& ctx, const Volume& v, const std::vector<float>& values, const AttributeParams& p,
                                    const Progress& progress, const std::vector<std::uint8_t>* size_where) {
    AttributeVolume out = empty_attributes(v, values, p);
    const std::size_t nx = v.dims[0], ny = v.dims[1], nz = v.dims[2], slice = nx * ny, cols = p.attributes.size();
    if (out.values.empty()) return out;
    const bool want_size = wants(p, RuleAttribute::size);
    const std::size_t halo = std::max<std::size_t>({1, static_cast<std::size_t>(p.std_window[2] / 2), want_size ? static_cast<std::size_t>(p.size_steps) : 0});
    const auto slabs = gpu::z_slabs(ctx, nx, ny, nz, halo, 4, 4 * cols);
    const gpu::SlabExtent largest = gpu::largest_slab(slabs);
    const std::size_t max_in = largest.input_slices * slice, max_out = largest.output_slices * slice;
    gpu::ComputePipeline pipeline(ctx, {.spirv = spirv::rule_attributes,
                                        .bindings = {vk::DescriptorType::eStorageBuffer, vk::DescriptorType::eStorageBuffer, vk::DescriptorType::eStorageBuffer},
                                        .push_constant_bytes = sizeof(Push),
                                        .specialization = {kGroup, 1, 1},
                                        .max_sets = 1});
    gpu::Buffer in(ctx, max_in * 4, vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device);
    gpu::Buffer result(ctx, max_out * 4 * cols, vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device);
    gpu::Buffer where(ctx, (max_out + 31) / 32 * 4, vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device);
    const gpu::Resource res[] = {gpu::Resource::storage_buffer(in), gpu::Resource::storage_buffer(result), gpu::Resource::storage_buffer(where)};
    const vk::DescriptorSet set = pipeline.make_set(res);
    Push push{};
    push.dims[0] = static_cast<std::uint32_t>(nx);
    push.dims[1] = static_cast<std::uint32_t>(ny);
    push.dims[2] = static_cast<std::uint32_t>(nz);
    push.run[2] = static_cast<std::uint32_t>(cols);
    for (int k = 0; k < 3; ++k) push.spacing[k] = static_cast<float>(v.spacing[k]);
    push.spacing[3] = tolerance_of(v, p);
    for (int k = 0; k < 3; ++k) push.window[k] = static_cast<std::uint32_t>(p.std_window[k] / 2);
    push.window[3] = static_cast<std::uint32_t>(p.size_steps);
    // Columns the caller did not ask for are not computed (window radius 0 / no steps would
    // still cost reads): the shader checks which attributes appear.
    for (std::size_t c = 0; c < 4; ++c) push.order[c] = c < cols ? static_cast<std::uint32_t>(p.attributes[c]) : 0xffffffffu;
    auto prepare = [&](const gpu::ZSlab& s, Push& q) {
        in.upload(std::as_bytes(std::span(values.data() + s.lo * slice, (s.hi - s.lo) * slice)));
        const std::size_t count = (s.z1 - s.z0) * slice;
        const std::vector<std::uint32_t> bits = voxel_bits(size_where, s.z0 * slice, count);
        where.upload(std::as_bytes(std::span(bits)));
        q.dims[3] = static_cast<std::uint32_t>(s.lo);
        q.run[0] = static_cast<std::uint32_t>(count);
        q.run[3] = static_cast<std::uint32_t>(s.z0);
        return count;
    };
    auto collect = [&](const gpu::ZSlab& s, std::size_t count) {
        result.download(std::as_writable_bytes(std::span(out.values.data() + s.z0 * slice * cols, count * cols)));
    };
    gpu::run_slabs(ctx, pipeline, set, kGroup, push, slabs, progress, {"attributes", "rule attributes"}, prepare, collect);
    return out;
}

std::vector<AttributeScale> fit_attribute_scales(const Volume& v, const AttributeVolume& a, const AttributeParams& p,
                                                 const std::vector<std::uint8_t>& background) {
    std::vector<AttributeScale> scales;
    const std::size_t n = v.voxel_count();
    for (int c = 0; c < a.columns; ++c) {
        AttributeScale s;
        switch (p.attributes[c]) {
            case RuleAttribute::intensity: {
                const ValueRange r = value_range(v);
                s = {r.min, r.max > r.min ? r.max : r.min + 1};
                break;
            }
            case RuleAttribute::gradient:
            case RuleAttribute::std_dev: {
                std::vector<float> kept;
                kept.reserve(n);
                for (std::size_t i = 0; i < n; ++i)
                    if (background.empty() || !background[i]) kept.push_back(a.values[i * a.columns + c]);
                double hi = 0;
                if (!kept.empty()) {
                    const std::size_t k = std::min(kept.size() - 1, static_cast<std::size_t>(0.995 * static_cast<double>(kept.size())));
                    std::nth_element(kept.begin(), kept.begin() + static_cast<std::ptrdiff_t>(k), kept.end());
                    hi = kept[k];
                    if (!(hi > 0)) hi = *std::max_element(kept.begin(), kept.end());
                }
                s = {0, hi > 0 ? hi : 1};
                break;
            }
            case RuleAttribute::size:
                s = {0, (2.0 * p.size_steps + 1) * std::min({v.spacing[0], v.spacing[1], v.spacing[2]})};
                break;
        }
        scales.push_back(s);
    }
    return scales;
}

std::vector<std::uint32_t> attribute_bins(const AttributeVolume& a, const std::vector<AttributeScale>& scales, int bins) {
    if (scales.size() != static_cast<std::size_t>(a.columns)) throw std::invalid_argument("attribute_bins: one scale per attribute");
    const std::size_t n = a.values.size() / std::max(a.columns, 1);
    std::vector<std::uint32_t> out(n);
    parallel_ranges(n, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            std::uint32_t packed = 0;
            for (int c = 0; c < a.columns; ++c) {
                const double x = std::clamp((a.values[i * a.columns + c] - scales[c].lo) / (scales[c].hi - scales[c].lo), 0.0, 1.0);
                const auto bin = std::min(bins - 1, static_cast<int>(x * bins));
                packed |= static_cast<std::uint32_t>(bin) << (8 * c);
            }
            out[i] = packed;
        }
    });
    return out;
}

}  // namespace vistf
