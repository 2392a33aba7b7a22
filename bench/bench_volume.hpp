#pragma once
// The benchmark volume: 256^3 u8. The Engine CT (256 x 256 x 128) with every slice
// repeated (real structure and empty space), or, without ../shared/data, a synthetic one
// of nested shells and blobs of the same size.
#include <cmath>
#include <filesystem>

#include "engine/io/volume_reader.hpp"

namespace vistf::bench {

inline Volume benchmark_volume(const std::filesystem::path& engine) {
    Volume out;
    out.dims = {256, 256, 256};
    out.type = ScalarType::u8;
    out.data.resize(out.voxel_count());
    out.source = "bench-256";
    if (std::filesystem::exists(engine)) {
        const Volume e = io::read_volume(engine);
        for (std::size_t z = 0; z < 256; ++z)
            std::copy_n(e.data.begin() + static_cast<std::ptrdiff_t>((z / 2) * 256 * 256), 256 * 256, out.data.begin() + static_cast<std::ptrdiff_t>(z * 256 * 256));
        out.source = engine.string() + " (slices doubled)";
        return out;
    }
    for (std::size_t z = 0; z < 256; ++z)
        for (std::size_t y = 0; y < 256; ++y)
            for (std::size_t x = 0; x < 256; ++x) {
                const double r = std::sqrt((x - 127.5) * (x - 127.5) + (y - 127.5) * (y - 127.5) + (z - 127.5) * (z - 127.5));
                double v = (r > 100 && r < 108) ? 200 : (r > 60 && r < 64) ? 150 : 0;
                v += 40 * std::sin(x * 0.1) * std::sin(y * 0.13) * std::sin(z * 0.07) * (r < 100);
                out.data[out.index(x, y, z)] = static_cast<std::byte>(std::clamp(v, 0.0, 255.0));
            }
    return out;
}

}  // namespace vistf::bench
