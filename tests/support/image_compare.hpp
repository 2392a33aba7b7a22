#pragma once
// Image comparison with the project's tolerance: per channel |a - b| <= max_diff on all but
// a fraction `allowed_fraction` of pixels. On failure, writes actual, expected and a
// difference image under build/test-output/ and says where.
#include <filesystem>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "engine/render/image_io.hpp"

namespace vistf::test {

struct ImageTolerance {
    int max_diff = 2;                 ///< per channel, in 1/255
    double allowed_fraction = 0.001;  ///< of pixels that may exceed it
    /// Bit-for-bit (8-bit channels): what lavapipe gives against the C++ reference.
    static ImageTolerance exact() { return {0, 0.0}; }
};

inline std::filesystem::path test_output_dir() {
    const auto d = std::filesystem::path(VISTF_BINARY_DIR) / "test-output";
    std::filesystem::create_directories(d);
    return d;
}

inline ::testing::AssertionResult images_match(const std::string& name, std::uint32_t w, std::uint32_t h, const std::vector<std::uint8_t>& actual,
                                                const std::vector<std::uint8_t>& expected, ImageTolerance tol = {}) {
    if (actual.size() != expected.size() || actual.size() != 4 * std::size_t{w} * h)
        return ::testing::AssertionFailure() << name << ": image sizes differ";
    std::size_t bad = 0;
    int worst = 0;
    std::size_t worst_at = 0;
    std::vector<std::uint8_t> diff(actual.size(), 255);
    for (std::size_t p = 0; p < std::size_t{w} * h; ++p) {
        int d = 0;
        for (int c = 0; c < 4; ++c) d = std::max(d, std::abs(int(actual[4 * p + c]) - int(expected[4 * p + c])));
        if (d > tol.max_diff) ++bad;
        if (d > worst) { worst = d; worst_at = p; }
        const auto amp = static_cast<std::uint8_t>(std::min(255, d * 16));
        diff[4 * p] = amp;
        diff[4 * p + 1] = diff[4 * p + 2] = d > tol.max_diff ? 0 : amp;
    }
    const double fraction = static_cast<double>(bad) / (std::size_t{w} * h);
    if (fraction <= tol.allowed_fraction) return ::testing::AssertionSuccess();
    const auto dir = test_output_dir();
    write_png(dir / (name + "_actual.png"), w, h, actual);
    write_png(dir / (name + "_expected.png"), w, h, expected);
    write_png(dir / (name + "_diff.png"), w, h, diff);
    return ::testing::AssertionFailure() << name << ": " << bad << " pixels (" << 100 * fraction << "%) differ by more than " << tol.max_diff
                                         << "/255; worst " << worst << "/255 at pixel (" << worst_at % w << ", " << worst_at / w
                                         << "); images written to " << dir.string() << "/" << name << "_{actual,expected,diff}.png";
}

}  // namespace vistf::test
