#include "compute/rules/local_frequency.hpp"

#include "compute/rules/attributes.hpp"

#include <algorithm>
#include <shaders/spirv.hpp>

#include "engine/gpu/buffer.hpp"
#include "engine/gpu/compute_pipeline.hpp"
#include "engine/gpu/slabs.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/parallel.hpp"

namespace vistf {

namespace {

constexpr int kMaxGroups = 64;  // 4 attributes x 16 value bins: the shader's counter array

void check(const BinnedVolume& v, const FrequencyParams& p) {
    validate(p);
    if (!v.bins || v.bins->size() != v.dims[0] * v.dims[1] * v.dims[2]) throw std::invalid_argument("local frequency: bins do not match dims");
    if (v.attributes < 1 || v.attributes * p.value_bins > kMaxGroups) throw std::invalid_argument("local frequency: 1..4 attributes of at most 16 bins");
    if (v.bins->size() > 0xffffffffull) throw InputError("local frequency: volumes over 2^32 voxels are not supported");
}

// The window's bin counts of voxel (x, y, z); returns the number of voxels in it.
std::uint32_t window_counts(const BinnedVolume& v, const std::array<int, 3>& rad, int nv, std::size_t i, std::uint32_t* counts) {
    const int nx = static_cast<int>(v.dims[0]), ny = static_cast<int>(v.dims[1]), nz = static_cast<int>(v.dims[2]);
    const int x = static_cast<int>(i % v.dims[0]), y = static_cast<int>((i / v.dims[0]) % v.dims[1]), z = static_cast<int>(i / (v.dims[0] * v.dims[1]));
    std::fill(counts, counts + v.attributes * nv, 0u);
    const int x0 = std::max(x - rad[0], 0), x1 = std::min(x + rad[0], nx - 1);
    const int y0 = std::max(y - rad[1], 0), y1 = std::min(y + rad[1], ny - 1);
    const int z0 = std::max(z - rad[2], 0), z1 = std::min(z + rad[2], nz - 1);
    const auto& bins = *v.bins;
    for (int k = z0; k <= z1; ++k)
        for (int j = y0; j <= y1; ++j)
            for (int l = x0; l <= x1; ++l) {
                const std::uint32_t b = bins[static_cast<std::size_t>(l) + v.dims[0] * (static_cast<std::size_t>(j) + v.dims[1] * static_cast<std::size_t>(k))];
                for (int a = 0; a < v.attributes; ++a) ++counts[a * nv + ((b >> (8 * a)) & 255u)];
            }
    return static_cast<std::uint32_t>((x1 - x0 + 1) * (y1 - y0 + 1) * (z1 - z0 + 1));
}

std::uint32_t interval(std::uint32_t count, std::uint32_t total, std::uint32_t nf) { return std::min(nf - 1, count * nf / total); }

struct Push {
    std::uint32_t dims[4];    // nx, ny, nz, lo (first stored slice)
    std::uint32_t run[4];     // count, first of this dispatch, mode (0 signatures, 1 rule counts), z0
    std::uint32_t radius[4];  // x, y, z, attributes
    std::uint32_t bins[4];    // n_v, n_f, output words per voxel (mode 0)
};
static_assert(sizeof(Push) == 64);

constexpr std::uint32_t kGroup = 64;

// Runs the kernel slab by slab; `rows(slab)` lists mode 0's voxels of a slab, `emit(slab,
// count, words)` stores what one slab produced.
template <class Rows, class Emit>
void run_frequency_kernel(const gpu::Context& ctx, const BinnedVolume& v, const FrequencyParams& p, std::uint32_t mode, std::size_t words_per_row,
               const std::vector<std::uint32_t>& masks, Rows&& rows, Emit&& emit, const Progress& progress, const char* stage,
               const std::vector<std::uint8_t>* where) {
    const std::size_t nx = v.dims[0], ny = v.dims[1], nz = v.dims[2], slice = nx * ny;
    const auto rad = window_radii(p);
    const auto slabs = gpu::z_slabs(ctx, nx, ny, nz, static_cast<std::size_t>(rad[2]), 4, 4 * words_per_row + (mode == 0 ? 4 : 0));
    const std::size_t max_in = gpu::largest_slab(slabs).input_slices * slice;
    std::size_t max_rows = 1;
    for (const auto& s : slabs) max_rows = std::max(max_rows, mode == 0 ? rows(s).size() : (s.z1 - s.z0) * slice);
    gpu::ComputePipeline pipeline(ctx, {.spirv = spirv::local_frequency,
                                        .bindings = {vk::DescriptorType::eStorageBuffer, vk::DescriptorType::eStorageBuffer,
                                                     vk::DescriptorType::eStorageBuffer, vk::DescriptorType::eStorageBuffer,
                                                     vk::DescriptorType::eStorageBuffer},
                                        .push_constant_bytes = sizeof(Push),
                                        .specialization = {kGroup, 1, 1},
                                        .max_sets = 1});
    gpu::Buffer in(ctx, max_in * 4, vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device);
    gpu::Buffer list(ctx, mode == 0 ? max_rows * 4 : 4, vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device);
    gpu::Buffer mask_buffer(ctx, std::max<std::size_t>(4, masks.size() * 4), vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device);
    gpu::Buffer out(ctx, max_rows * 4 * words_per_row, vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device);
    gpu::Buffer where_bits(ctx, mode == 1 ? (max_rows + 31) / 32 * 4 : 4, vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device);
    if (!masks.empty()) mask_buffer.upload_span(std::span(masks));
    const gpu::Resource res[] = {gpu::Resource::storage_buffer(in), gpu::Resource::storage_buffer(list), gpu::Resource::storage_buffer(mask_buffer),
                                 gpu::Resource::storage_buffer(out), gpu::Resource::storage_buffer(where_bits)};
    const vk::DescriptorSet set = pipeline.make_set(res);
    Push push{};
    push.dims[0] = static_cast<std::uint32_t>(nx);
    push.dims[1] = static_cast<std::uint32_t>(ny);
    push.dims[2] = static_cast<std::uint32_t>(nz);
    push.run[2] = mode;
    for (int k = 0; k < 3; ++k) push.radius[k] = static_cast<std::uint32_t>(rad[k]);
    push.radius[3] = static_cast<std::uint32_t>(v.attributes);
    push.bins[0] = static_cast<std::uint32_t>(p.value_bins);
    push.bins[1] = static_cast<std::uint32_t>(p.frequency_bins);
    push.bins[2] = static_cast<std::uint32_t>(words_per_row);
    auto prepare = [&](const gpu::ZSlab& s, Push& q) -> std::size_t {
        const std::vector<std::uint32_t> r = rows(s);
        const std::size_t count = mode == 0 ? r.size() : (s.z1 - s.z0) * slice;
        if (count == 0) return 0;
        in.upload(std::as_bytes(std::span(v.bins->data() + s.lo * slice, (s.hi - s.lo) * slice)));
        if (mode == 0) list.upload_span(std::span(r));
        if (mode == 1) {
            const std::vector<std::uint32_t> bits = voxel_bits(where, s.z0 * slice, count);
            where_bits.upload(std::as_bytes(std::span(bits)));
        }
        q.dims[3] = static_cast<std::uint32_t>(s.lo);
        q.run[0] = static_cast<std::uint32_t>(count);
        q.run[3] = static_cast<std::uint32_t>(s.z0);
        return count;
    };
    auto collect = [&](const gpu::ZSlab& s, std::size_t count) { emit(s, count, out.download_vector<std::uint32_t>(count * words_per_row)); };
    gpu::run_slabs(ctx, pipeline, set, kGroup, push, slabs, progress, {stage, stage}, prepare, collect);
}

}  // namespace

Signatures local_signatures_reference(const BinnedVolume& v, const std::vector<std::uint32_t>& voxels, const FrequencyParams& p) {
    check(v, p);
    Signatures s;
    s.groups = v.attributes * p.value_bins;
    s.intervals.resize(voxels.size() * static_cast<std::size_t>(s.groups));
    const auto rad = window_radii(p);
    parallel_ranges(voxels.size(), [&](std::size_t b, std::size_t e) {
        std::uint32_t counts[kMaxGroups];
        for (std::size_t r = b; r < e; ++r) {
            const std::uint32_t total = window_counts(v, rad, p.value_bins, voxels[r], counts);
            for (int g = 0; g < s.groups; ++g)
                s.intervals[r * s.groups + g] = static_cast<std::uint8_t>(interval(counts[g], total, static_cast<std::uint32_t>(p.frequency_bins)));
        }
    });
    return s;
}

std::vector<std::uint8_t> rule_counts_reference(const BinnedVolume& v, const std::vector<std::uint32_t>& masks, const FrequencyParams& p,
                                                const std::vector<std::uint8_t>* where) {
    check(v, p);
    const int groups = v.attributes * p.value_bins;
    if (masks.size() != static_cast<std::size_t>(groups)) throw std::invalid_argument("rule counts: one mask per group");
    std::vector<std::uint8_t> out(v.bins->size());
    const auto rad = window_radii(p);
    parallel_ranges(out.size(), [&](std::size_t b, std::size_t e) {
        std::uint32_t counts[kMaxGroups];
        for (std::size_t i = b; i < e; ++i) {
            if (where && !where->empty() && !(*where)[i]) continue;
            const std::uint32_t total = window_counts(v, rad, p.value_bins, i, counts);
            std::uint32_t n = 0;
            for (int g = 0; g < groups; ++g) n += (masks[g] >> interval(counts[g], total, static_cast<std::uint32_t>(p.frequency_bins))) & 1u;
            out[i] = static_cast<std::uint8_t>(n);
        }
    });
    return out;
}

Signatures local_signatures_gpu(const gpu::Context& ctx, const BinnedVolume& v, const std::vector<std::uint32_t>& voxels, const FrequencyParams& p,
                                const Progress& progress) {
    check(v, p);
    Signatures s;
    s.groups = v.attributes * p.value_bins;
    s.intervals.resize(voxels.size() * static_cast<std::size_t>(s.groups));
    if (voxels.empty()) return s;
    const std::size_t slice = v.dims[0] * v.dims[1], words = (static_cast<std::size_t>(s.groups) + 3) / 4;
    std::size_t row = 0;
    auto rows = [&](const gpu::ZSlab& slab) {
        const auto first = std::lower_bound(voxels.begin(), voxels.end(), static_cast<std::uint32_t>(slab.z0 * slice));
        const auto last = std::lower_bound(voxels.begin(), voxels.end(), static_cast<std::uint32_t>(slab.z1 * slice));
        std::vector<std::uint32_t> local(first, last);
        for (auto& i : local) i -= static_cast<std::uint32_t>(slab.lo * slice);
        return local;
    };
    auto emit = [&](const gpu::ZSlab&, std::size_t count, const std::vector<std::uint32_t>& packed) {
        for (std::size_t r = 0; r < count; ++r, ++row)
            for (int g = 0; g < s.groups; ++g) s.intervals[row * s.groups + g] = static_cast<std::uint8_t>(packed[r * words + g / 4] >> (8 * (g % 4)));
    };
    run_frequency_kernel(ctx, v, p, 0, words, {}, rows, emit, progress, "local distributions", nullptr);
    return s;
}

std::vector<std::uint8_t> rule_counts_gpu(const gpu::Context& ctx, const BinnedVolume& v, const std::vector<std::uint32_t>& masks, const FrequencyParams& p,
                                          const Progress& progress, const std::vector<std::uint8_t>* where) {
    check(v, p);
    if (masks.size() != static_cast<std::size_t>(v.attributes * p.value_bins)) throw std::invalid_argument("rule counts: one mask per group");
    std::vector<std::uint8_t> out(v.bins->size());
    if (out.empty()) return out;
    const std::size_t slice = v.dims[0] * v.dims[1];
    auto rows = [](const gpu::ZSlab&) { return std::vector<std::uint32_t>{}; };
    auto emit = [&](const gpu::ZSlab& slab, std::size_t count, const std::vector<std::uint32_t>& n) {
        for (std::size_t r = 0; r < count; ++r) out[slab.z0 * slice + r] = static_cast<std::uint8_t>(n[r]);
    };
    run_frequency_kernel(ctx, v, p, 1, 1, masks, rows, emit, progress, "rule counts", where);
    return out;
}

}  // namespace vistf
