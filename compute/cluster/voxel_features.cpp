#include "compute/cluster/voxel_features.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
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

bool needs_local_statistics(const std::vector<VoxelFeature>& f) {
    return std::any_of(f.begin(), f.end(), [](VoxelFeature x) { return x >= VoxelFeature::mean; });
}

// Each line mirrors shaders/voxel_features.comp, operation for operation, so both round alike.
std::array<float, kVoxelFeatureCount> features_at(const VoxelGrid& g, int x, int y, int z, int radius, float value_min, float entropy_scale, int bins,
                                                  bool local) {
    std::array<float, kVoxelFeatureCount> f{};
    const float c = g.at(x, y, z);
    f[0] = c;
    const CentralDifferences cd = central_differences(g, x, y, z);
    const int xm = cd.xm, xp = cd.xp, ym = cd.ym, yp = cd.yp, zm = cd.zm, zp = cd.zp;
    const float dx = cd.dx, dy = cd.dy, dz = cd.dz, gx = cd.gx, gy = cd.gy, gz = cd.gz, g2 = cd.g2;
    f[1] = std::sqrt(g2);
    // Second derivatives: three-point stencils centred at the nearest interior voxel.
    auto second = [](float a, float b, float d, float h) { return (a - 2.0f * b + d) / (h * h); };
    float hxx = 0, hyy = 0, hzz = 0;
    if (g.nx >= 3) { const int cx = std::clamp(x, 1, g.nx - 2); hxx = second(g.at(cx + 1, y, z), g.at(cx, y, z), g.at(cx - 1, y, z), g.hx); }
    if (g.ny >= 3) { const int cy = std::clamp(y, 1, g.ny - 2); hyy = second(g.at(x, cy + 1, z), g.at(x, cy, z), g.at(x, cy - 1, z), g.hy); }
    if (g.nz >= 3) { const int cz = std::clamp(z, 1, g.nz - 2); hzz = second(g.at(x, y, cz + 1), g.at(x, y, cz), g.at(x, y, cz - 1), g.hz); }
    const float hxy = dx > 0 && dy > 0 ? (g.at(xp, yp, z) - g.at(xp, ym, z) - g.at(xm, yp, z) + g.at(xm, ym, z)) / (dx * dy) : 0.0f;
    const float hxz = dx > 0 && dz > 0 ? (g.at(xp, y, zp) - g.at(xp, y, zm) - g.at(xm, y, zp) + g.at(xm, y, zm)) / (dx * dz) : 0.0f;
    const float hyz = dy > 0 && dz > 0 ? (g.at(x, yp, zp) - g.at(x, yp, zm) - g.at(x, ym, zp) + g.at(x, ym, zm)) / (dy * dz) : 0.0f;
    if (g2 > 0) {
        const float q = gx * (hxx * gx + hxy * gy + hxz * gz) + gy * (hxy * gx + hyy * gy + hyz * gz) + gz * (hxz * gx + hyz * gy + hzz * gz);
        f[2] = q / g2;
    }
    if (!local) return f;
    // One pass: the moments and, through the sample hook, the histogram.
    std::uint32_t hist[64] = {};
    const WindowStatistics w = window_statistics(g, x, y, z, {radius, radius, radius}, c, true, [&](float s) {
        const int b = std::min(bins - 1, static_cast<int>((s - value_min) * entropy_scale));
        hist[std::max(b, 0)] += 1;
    });
    f[3] = w.mean;
    f[4] = w.sd;
    float plogp = 0;
    for (int b = 0; b < bins; ++b)
        if (hist[b] > 0) {
            const auto cb = static_cast<float>(hist[b]);
            plogp += cb * std::log2(cb);
        }
    f[5] = std::log2(w.count) - plogp / w.count;
    if (w.sd > 0) {
        f[6] = w.m3 / (w.var * w.sd);
        f[7] = w.m4 / (w.var * w.var);
    }
    return f;
}

float entropy_scale(const FeatureInput& in, const FeatureParams& p) {
    const float range = in.value_max - in.value_min;
    return range > 0 ? static_cast<float>(p.entropy_bins) / range : 0.0f;
}

// Checks the parameters and the input; the table sized for the result.
FeatureTable empty_table(const FeatureInput& in, const FeatureParams& p) {
    validate(p);
    if (!in.values || in.values->size() != in.dims[0] * in.dims[1] * in.dims[2]) throw std::invalid_argument("voxel features: values do not match dims");
    if (in.values->size() > 0xffffffffull) throw InputError("voxel features: volumes over 2^32 voxels are not supported");
    FeatureTable t;
    t.rows = in.voxels.size();
    t.columns = static_cast<int>(p.features.size());
    t.values.resize(t.rows * p.features.size());
    return t;
}

}  // namespace

FeatureTable voxel_features_reference(const FeatureInput& in, const FeatureParams& p) {
    FeatureTable t = empty_table(in, p);
    const VoxelGrid g{static_cast<int>(in.dims[0]), static_cast<int>(in.dims[1]), static_cast<int>(in.dims[2]), static_cast<float>(in.spacing[0]),
                      static_cast<float>(in.spacing[1]), static_cast<float>(in.spacing[2]), in.values->data()};
    const bool local = needs_local_statistics(p.features);
    const float es = entropy_scale(in, p);
    parallel_ranges(t.rows, [&](std::size_t b, std::size_t e) {
        for (std::size_t r = b; r < e; ++r) {
            const std::size_t i = in.voxels[r], nx = in.dims[0], ny = in.dims[1];
            const auto f = features_at(g, static_cast<int>(i % nx), static_cast<int>((i / nx) % ny), static_cast<int>(i / (nx * ny)), p.neighbourhood / 2,
                                       in.value_min, es, p.entropy_bins, local);
            for (std::size_t c = 0; c < p.features.size(); ++c) t.values[r * p.features.size() + c] = f[static_cast<int>(p.features[c])];
        }
    });
    return t;
}

namespace {

struct Push {
    std::uint32_t dims[4];     // nx, ny, nz, z0 of the slab's first stored slice
    std::uint32_t run[4];      // voxel count of the slab, first voxel of this dispatch, columns, radius
    float spacing[4];          // hx, hy, hz, value_min
    float entropy[4];          // scale, bins, local statistics (0/1), unused
    std::uint32_t order[8];    // feature index per output column
};
static_assert(sizeof(Push) == 96);

constexpr std::uint32_t kGroup = 64;

}  // namespace

FeatureTable voxel_features_gpu(const gpu::Context& ctx, const FeatureInput& in, const FeatureParams& p, const Progress& progress) {
    FeatureTable t = empty_table(in, p);
    if (t.rows == 0) return t;
    const std::size_t nx = in.dims[0], ny = in.dims[1], nz = in.dims[2], slice = nx * ny;
    const std::uint32_t radius = static_cast<std::uint32_t>(p.neighbourhood / 2);
    // A halo of `radius` slices, at least 1 for the derivatives.
    const std::size_t halo = std::max<std::uint32_t>(radius, 1);
    const std::size_t row_bytes = 4 * p.features.size();
    const auto slabs = gpu::z_slabs(ctx, nx, ny, nz, halo, 4, row_bytes);
    const gpu::SlabExtent largest = gpu::largest_slab(slabs);

    gpu::ComputePipeline pipeline(ctx, {.spirv = spirv::voxel_features,
                                        .bindings = {vk::DescriptorType::eStorageBuffer, vk::DescriptorType::eStorageBuffer, vk::DescriptorType::eStorageBuffer},
                                        .push_constant_bytes = sizeof(Push),
                                        .specialization = {kGroup, 1, 1},
                                        .max_sets = 1});
    gpu::Buffer values(ctx, largest.input_slices * slice * 4, vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device);
    gpu::Buffer voxels(ctx, std::max<std::size_t>(4, largest.output_slices * slice * 4), vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device);
    gpu::Buffer out(ctx, std::max<std::size_t>(4, largest.output_slices * slice * row_bytes), vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device);
    const gpu::Resource res[] = {gpu::Resource::storage_buffer(values), gpu::Resource::storage_buffer(voxels), gpu::Resource::storage_buffer(out)};
    const vk::DescriptorSet set = pipeline.make_set(res);

    Push push{};
    push.dims[0] = static_cast<std::uint32_t>(nx);
    push.dims[1] = static_cast<std::uint32_t>(ny);
    push.dims[2] = static_cast<std::uint32_t>(nz);
    push.run[2] = static_cast<std::uint32_t>(p.features.size());
    push.run[3] = radius;
    for (int k = 0; k < 3; ++k) push.spacing[k] = static_cast<float>(in.spacing[k]);
    push.spacing[3] = in.value_min;
    push.entropy[0] = entropy_scale(in, p);
    push.entropy[1] = static_cast<float>(p.entropy_bins);
    push.entropy[2] = needs_local_statistics(p.features) ? 1.0f : 0.0f;
    for (std::size_t c = 0; c < p.features.size(); ++c) push.order[c] = static_cast<std::uint32_t>(p.features[c]);

    std::size_t row = 0;
    auto prepare = [&](const gpu::ZSlab& slab, Push& q) -> std::size_t {
        const auto first = std::lower_bound(in.voxels.begin(), in.voxels.end(), static_cast<std::uint32_t>(slab.z0 * slice));
        const auto last = std::lower_bound(in.voxels.begin(), in.voxels.end(), static_cast<std::uint32_t>(slab.z1 * slice));
        const std::size_t count = static_cast<std::size_t>(last - first);
        if (count == 0) return 0;
        std::vector<std::uint32_t> local(first, last);
        for (auto& i : local) i -= static_cast<std::uint32_t>(slab.lo * slice);
        values.upload(std::as_bytes(std::span(in.values->data() + slab.lo * slice, (slab.hi - slab.lo) * slice)));
        voxels.upload(std::as_bytes(std::span(local)));
        q.dims[3] = static_cast<std::uint32_t>(slab.lo);
        q.run[0] = static_cast<std::uint32_t>(count);
        return count;
    };
    auto collect = [&](const gpu::ZSlab&, std::size_t count) {
        out.download(std::as_writable_bytes(std::span(t.values.data() + row * p.features.size(), count * p.features.size())));
        row += count;
    };
    gpu::run_slabs(ctx, pipeline, set, kGroup, push, slabs, progress, {"features", "voxel features"}, prepare, collect);
    return t;
}

FeatureNormalization fit_normalization(const FeatureTable& t, const std::string& kind) {
    if (kind != "zscore" && kind != "minmax") throw InvalidParameter("normalization", "\"" + kind + "\"", "zscore or minmax");
    FeatureNormalization n;
    n.kind = kind;
    for (int c = 0; c < t.columns; ++c) {
        double lo = 1e300, hi = -1e300, sum = 0, sum2 = 0;
        for (std::size_t r = 0; r < t.rows; ++r) {
            const double v = t.row(r)[c];
            lo = std::min(lo, v);
            hi = std::max(hi, v);
            sum += v;
        }
        const double mean = t.rows ? sum / static_cast<double>(t.rows) : 0;
        for (std::size_t r = 0; r < t.rows; ++r) sum2 += (t.row(r)[c] - mean) * (t.row(r)[c] - mean);
        const double sd = t.rows ? std::sqrt(sum2 / static_cast<double>(t.rows)) : 0;
        // A constant feature maps to 0 and takes no part in the distances.
        if (kind == "zscore") {
            n.offset.push_back(mean);
            n.scale.push_back(sd > 0 ? sd : 1);
        } else {
            n.offset.push_back(lo);
            n.scale.push_back(hi > lo ? hi - lo : 1);
        }
    }
    return n;
}

void normalize(FeatureTable& t, const FeatureNormalization& n) {
    if (n.offset.size() != static_cast<std::size_t>(t.columns)) throw std::invalid_argument("normalize: columns differ from the normalization");
    parallel_ranges(t.rows, [&](std::size_t b, std::size_t e) {
        for (std::size_t r = b; r < e; ++r)
            for (int c = 0; c < t.columns; ++c) {
                float& v = t.values[r * t.columns + c];
                v = static_cast<float>((v - n.offset[c]) / n.scale[c]);
            }
    });
}

}  // namespace vistf
