#pragma once
// The rules tests' phantom: a bright noisy ball (the target, label 1) inside a dimmer shell
// with a bright speck of the ball's intensity in it, in air: 32^3 f32 with a NRRD header
// (p.nhdr), and its labels (l.nhdr).
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>

namespace vistf::test {

/// `ball_radius` 7 is the phantom every rules test learns on; another radius makes a volume
/// the template fits poorly.
inline void write_rules_phantom(const std::filesystem::path& dir, double ball_radius = 7) {
    std::ofstream v(dir / "p.raw", std::ios::binary), l(dir / "l.raw", std::ios::binary);
    std::mt19937 rng(1);
    std::normal_distribution<float> noise(0, 20);
    for (int z = 0; z < 32; ++z)
        for (int y = 0; y < 32; ++y)
            for (int x = 0; x < 32; ++x) {
                const double r = std::hypot(x - 15.5, y - 15.5, z - 15.5);
                const bool ball = r < ball_radius, speck = std::hypot(x - 15.5, y - 4.5, z - 15.5) < 1.5;
                const float value = ball || speck ? 600.0f + noise(rng) : r < 13 ? 300.0f + noise(rng) : 0.0f;
                v.write(reinterpret_cast<const char*>(&value), 4);
                const std::uint8_t b = ball;
                l.write(reinterpret_cast<const char*>(&b), 1);
            }
    std::ofstream(dir / "p.nhdr") << "NRRD0004\ntype: float\ndimension: 3\nsizes: 32 32 32\nendian: little\nencoding: raw\ndata file: p.raw\n";
    std::ofstream(dir / "l.nhdr") << "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 32 32 32\nencoding: raw\ndata file: l.raw\n";
}

}  // namespace vistf::test
