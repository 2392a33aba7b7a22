#pragma once
// The readers' corpus fixture (tests/corpus/make_corpus.py): 4 x 3 x 2 voxels of 0.5 x 0.75 x
// 2 mm, voxel (x, y, z) of frame f stored as x + 10 y + 100 z + 1000 f.
#include <array>
#include <cstdint>

#include <gtest/gtest.h>

#include "engine/volume/volume.hpp"

namespace vistf::test {

/// `value_of` maps the stored number to the value the reader gives (its scaling).
template <class F>
void expect_fixture(const Volume& v, std::int64_t frame, F&& value_of) {
    ASSERT_EQ(v.dims, (std::array<std::size_t, 3>{4, 3, 2}));
    EXPECT_NEAR(v.spacing[0], 0.5, 1e-6);
    EXPECT_NEAR(v.spacing[1], 0.75, 1e-6);
    EXPECT_NEAR(v.spacing[2], 2.0, 1e-6);
    for (std::size_t z = 0; z < 2; ++z)
        for (std::size_t y = 0; y < 3; ++y)
            for (std::size_t x = 0; x < 4; ++x) {
                const int stored = static_cast<int>(x + 10 * y + 100 * z + 1000 * static_cast<std::size_t>(frame));
                ASSERT_EQ(v.value(v.index(x, y, z)), value_of(stored)) << "at " << x << "," << y << "," << z << " frame " << frame;
            }
}

}  // namespace vistf::test
