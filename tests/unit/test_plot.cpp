// Plot axes (engine/render/plot.cpp): an integer axis (epochs, generations) gets whole-number
// ticks; it read "2.25 epochs" and "27.25 generations" before.
#include <cmath>

#include <gtest/gtest.h>

#include "engine/render/plot.hpp"

using namespace vistf;

TEST(Plot, AWholeNumberAxisGetsWholeNumberTicks) {
    for (const auto& [first, last] : std::vector<std::pair<double, double>>{{0, 9}, {1, 28}, {0, 3}, {0, 1}, {5, 1000}}) {
        const auto ticks = x_ticks(first, last);
        ASSERT_GE(ticks.size(), 2u) << first << ".." << last;
        EXPECT_LE(ticks.size(), 5u) << first << ".." << last;
        EXPECT_EQ(ticks.front(), first);
        for (double t : ticks) {
            EXPECT_EQ(t, std::round(t)) << first << ".." << last;
            EXPECT_LE(t, last);
        }
    }
    // A fractional axis keeps its ends and three ticks between.
    const auto f = x_ticks(0, 0.5);
    ASSERT_EQ(f.size(), 5u);
    EXPECT_DOUBLE_EQ(f[1], 0.125);
}
