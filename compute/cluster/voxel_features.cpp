#include "compute/cluster/voxel_features.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <shaders/spirv.hpp>

#include "engine/gpu/barriers.hpp"
#include "engine/gpu/buffer.hpp"
#include "engine/gpu/compute_pipeline.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/parallel.hpp"
#include "engine/util/text.hpp"

namespace vistf {

namespace {

bool needs_local_statistics(const std::vector<VoxelFeature>& f) {
    return std::any_of(f.begin(), f.end(), [](VoxelFeature x) { return x >= VoxelFeature::mean; });
}

// Each line mirrors shaders/voxel_features.comp, operation for operation, so both round alike.
struct Grid {
    std::size_t nx, ny, nz;
    float hx, hy, hz;
    const float* v;
    float at(std::size_t x, std::size_t y, std::size_t z) const { return v[x + nx * (y + ny * z)]; }
};

std::array<float, kVoxelFeatureCount> features_at(const Grid& g, std::size_t x, std::size_t y, std::size_t z, int radius, float value_min,
                                                  float entropy_scale, int bins, bool local) {
    std::array<float, kVoxelFeatureCount> f{};
    const float c = g.at(x, y, z);
    f[0] = c;
    auto lo = [](std::size_t i) { return i > 0 ? i - 1 : i; };
    auto hi = [](std::size_t i, std::size_t n) { return i + 1 < n ? i + 1 : i; };
    const std::size_t xm = lo(x), xp = hi(x, g.nx), ym = lo(y), yp = hi(y, g.ny), zm = lo(z), zp = hi(z, g.nz);
    const float dx = static_cast<float>(xp - xm) * g.hx, dy = static_cast<float>(yp - ym) * g.hy, dz = static_cast<float>(zp - zm) * g.hz;
    const float gx = dx > 0 ? (g.at(xp, y, z) - g.at(xm, y, z)) / dx : 0.0f;
    const float gy = dy > 0 ? (g.at(x, yp, z) - g.at(x, ym, z)) / dy : 0.0f;
    const float gz = dz > 0 ? (g.at(x, y, zp) - g.at(x, y, zm)) / dz : 0.0f;
    const float g2 = gx * gx + gy * gy + gz * gz;
    f[1] = std::sqrt(g2);
    // Second derivatives: three-point stencils centred at the nearest interior voxel.
    auto second = [](float a, float b, float d, float h) { return (a - 2.0f * b + d) / (h * h); };
    float hxx = 0, hyy = 0, hzz = 0;
    if (g.nx >= 3) { const std::size_t cx = std::clamp<std::size_t>(x, 1, g.nx - 2); hxx = second(g.at(cx + 1, y, z), g.at(cx, y, z), g.at(cx - 1, y, z), g.hx); }
    if (g.ny >= 3) { const std::size_t cy = std::clamp<std::size_t>(y, 1, g.ny - 2); hyy = second(g.at(x, cy + 1, z), g.at(x, cy, z), g.at(x, cy - 1, z), g.hy); }
    if (g.nz >= 3) { const std::size_t cz = std::clamp<std::size_t>(z, 1, g.nz - 2); hzz = second(g.at(x, y, cz + 1), g.at(x, y, cz), g.at(x, y, cz - 1), g.hz); }
    const float hxy = dx > 0 && dy > 0 ? (g.at(xp, yp, z) - g.at(xp, ym, z) - g.at(xm, yp, z) + g.at(xm, ym, z)) / (dx * dy) : 0.0f;
    const float hxz = dx > 0 && dz > 0 ? (g.at(xp, y, zp) - g.at(xp, y, zm) - g.at(xm, y, zp) + g.at(xm, y, zm)) / (dx * dz) : 0.0f;
    const float hyz = dy > 0 && dz > 0 ? (g.at(x, yp, zp) - g.at(x, yp, zm) - g.at(x, ym, zp) + g.at(x, ym, zm)) / (dy * dz) : 0.0f;
    if (g2 > 0) {
        const float q = gx * (hxx * gx + hxy * gy + hxz * gz) + gy * (hxy * gx + hyy * gy + hyz * gz) + gz * (hxz * gx + hyz * gy + hzz * gz);
        f[2] = q / g2;
    }
    if (!local) return f;
    const auto r = static_cast<std::size_t>(radius);
    const std::size_t x0 = x >= r ? x - r : 0, x1 = std::min(g.nx - 1, x + r);
    const std::size_t y0 = y >= r ? y - r : 0, y1 = std::min(g.ny - 1, y + r);
    const std::size_t z0 = z >= r ? z - r : 0, z1 = std::min(g.nz - 1, z + r);
    // One pass: moments of d = v - c about the centre value c (small numbers, so float keeps
    // them), then the central moments from them, and the histogram in the same loop.
    float s1 = 0, s2 = 0, s3 = 0, s4 = 0;
    std::uint32_t hist[64] = {};
    for (std::size_t k = z0; k <= z1; ++k)
        for (std::size_t j = y0; j <= y1; ++j)
            for (std::size_t i = x0; i <= x1; ++i) {
                const float s = g.at(i, j, k);
                const float d = s - c, d2 = d * d;
                s1 += d;
                s2 += d2;
                s3 += d2 * d;
                s4 += d2 * d2;
                const int b = std::min(bins - 1, static_cast<int>((s - value_min) * entropy_scale));
                hist[std::max(b, 0)] += 1;
            }
    const auto count = static_cast<float>((x1 - x0 + 1) * (y1 - y0 + 1) * (z1 - z0 + 1));
    const float mu = s1 / count, e2 = s2 / count, e3 = s3 / count, e4 = s4 / count;
    const float mean = c + mu;
    const float var = std::max(e2 - mu * mu, 0.0f), sd = std::sqrt(var);
    const float m3 = e3 - 3.0f * mu * e2 + 2.0f * mu * mu * mu;
    const float m4 = e4 - 4.0f * mu * e3 + 6.0f * mu * mu * e2 - 3.0f * mu * mu * mu * mu;
    f[3] = mean;
    f[4] = sd;
    float plogp = 0;
    for (int b = 0; b < bins; ++b)
        if (hist[b] > 0) {
            const auto cb = static_cast<float>(hist[b]);
            plogp += cb * std::log2(cb);
        }
    f[5] = std::log2(count) - plogp / count;
    if (sd > 0) {
        f[6] = m3 / (var * sd);
        f[7] = m4 / (var * var);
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
    const Grid g{in.dims[0], in.dims[1], in.dims[2], static_cast<float>(in.spacing[0]), static_cast<float>(in.spacing[1]),
                 static_cast<float>(in.spacing[2]), in.values->data()};
    const bool local = needs_local_statistics(p.features);
    const float es = entropy_scale(in, p);
    parallel_ranges(t.rows, [&](std::size_t b, std::size_t e) {
        for (std::size_t r = b; r < e; ++r) {
            const std::size_t i = in.voxels[r];
            const auto f = features_at(g, i % g.nx, (i / g.nx) % g.ny, i / (g.nx * g.ny), p.neighbourhood / 2, in.value_min, es, p.entropy_bins, local);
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
    // The slab's values (with a halo of `radius` slices, at least 1 for the derivatives) and its
    // outputs each take at most half the storage-buffer range.
    const std::uint64_t limit = std::min<std::uint64_t>(ctx.limits().maxStorageBufferRange, ctx.max_allocation()) / 2;
    const std::size_t halo = std::max<std::uint32_t>(radius, 1);
    const std::size_t row_bytes = 4 * p.features.size();
    if ((2 * halo + 1) * slice * 4 > limit || slice * row_bytes > limit)
        throw DeviceError(ctx.device_name() + ": one slice of " + std::to_string(nx) + "x" + std::to_string(ny) + " voxels with its neighbourhood exceeds the storage-buffer limit");
    const std::size_t max_slices = std::min<std::size_t>(limit / (slice * 4) - 2 * halo, limit / (slice * row_bytes));

    gpu::ComputePipeline pipeline(ctx, {.spirv = spirv::voxel_features,
                                        .bindings = {vk::DescriptorType::eStorageBuffer, vk::DescriptorType::eStorageBuffer, vk::DescriptorType::eStorageBuffer},
                                        .push_constant_bytes = sizeof(Push),
                                        .specialization = {kGroup, 1, 1},
                                        .max_sets = 1});
    const std::size_t value_slices = std::min(nz, max_slices + 2 * halo);
    gpu::Buffer values(ctx, value_slices * slice * 4, vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device);
    gpu::Buffer voxels(ctx, std::max<std::size_t>(4, std::min(nz, max_slices) * slice * 4), vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device);
    gpu::Buffer out(ctx, std::max<std::size_t>(4, std::min(nz, max_slices) * slice * row_bytes), vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device);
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
    for (std::size_t z = 0; z < nz; z += max_slices) {
        progress.throw_if_cancelled("voxel features");
        progress.report("features", static_cast<double>(z) / static_cast<double>(nz));
        const std::size_t z_end = std::min(nz, z + max_slices);
        const std::size_t lo = z >= halo ? z - halo : 0, hi = std::min(nz, z_end + halo);
        const auto first = std::lower_bound(in.voxels.begin(), in.voxels.end(), static_cast<std::uint32_t>(z * slice));
        const auto last = std::lower_bound(in.voxels.begin(), in.voxels.end(), static_cast<std::uint32_t>(z_end * slice));
        const std::size_t count = static_cast<std::size_t>(last - first);
        if (count == 0) continue;
        std::vector<std::uint32_t> local(first, last);
        for (auto& i : local) i -= static_cast<std::uint32_t>(lo * slice);
        values.upload(std::as_bytes(std::span(in.values->data() + lo * slice, (hi - lo) * slice)));
        voxels.upload(std::as_bytes(std::span(local)));
        push.dims[3] = static_cast<std::uint32_t>(lo);
        push.run[0] = static_cast<std::uint32_t>(count);
        ctx.submit_and_wait([&](vk::CommandBuffer cmd) {
            pipeline.dispatch_rows(cmd, set, count, kGroup, push, [](Push& q, std::uint32_t at) { q.run[1] = at; });
            gpu::barrier::compute_to_host(cmd);
        });
        out.download(std::as_writable_bytes(std::span(t.values.data() + row * p.features.size(), count * p.features.size())));
        row += count;
    }
    progress.report("features", 1);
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
