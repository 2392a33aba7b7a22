// The opacity level after Newton (compute/autotf/opacity_level.hpp) on one ray through two
// bins, front then back, where visibility has a closed form: vis_front = a_f,
// vis_back = (1 - a_f) a_b. Scaling both optical depths lets the dense back bin saturate
// while the faint front one grows, so D_JS to an even target first falls, then rises.
#include <cmath>

#include <gtest/gtest.h>

#include "compute/autotf/opacity_level.hpp"

using namespace vistf;

namespace {

VisibilityBins front_and_back(const std::vector<float>& a) {
    VisibilityBins v;
    v.intensity_bins = 2;
    v.gradient_bins = 1;
    v.e = {1.0, 1.0 - a[0]};
    v.vis = {a[0], (1.0 - a[0]) * a[1]};
    return v;
}

double js_of(const std::vector<float>& a, const std::vector<double>& q) { return js_divergence(front_and_back(a).distribution(), q); }

// What Newton would hand over: the opacities, their visibility and D_JS.
NewtonResult optimised(const std::vector<float>& a, const std::vector<double>& q) {
    NewtonResult n;
    n.opacity = a;
    n.final_visibility = front_and_back(a);
    n.js_divergence = {0.9, js_of(a, q)};
    return n;
}

const std::vector<double> kEven{0.5, 0.5};

}  // namespace

TEST(OpacityLevel, ScaledOpticalDepthIsADenserMedium) {
    const std::vector<float> a{0.0f, 0.1f, 0.5f};
    const std::vector<float> s = scaled_optical_depth(a, 2);
    EXPECT_EQ(s[0], 0.0f);
    EXPECT_NEAR(s[1], 1 - 0.9 * 0.9, 1e-6);
    EXPECT_NEAR(s[2], 0.75, 1e-6);
    EXPECT_EQ(scaled_optical_depth(a, 1), a);
}

TEST(OpacityLevel, AutoKeepsTheMostOpaqueLevelNoWorseThanNewtons) {
    const std::vector<float> a{0.2f, 0.6f};  // the front bin shows too little: p = (0.29, 0.71)
    const NewtonResult n = optimised(a, kEven);
    int calls = 0;
    const OpacityLevel l = choose_opacity_level(front_and_back, n, kEven, 1.0, kAutoOpacityScale, [&] { ++calls; });
    EXPECT_GT(l.scale, 1.0);
    EXPECT_LE(l.js_divergence, n.js_divergence.back());
    EXPECT_LT(l.js_divergence, 0.5 * n.js_divergence.back());  // here it is much better
    EXPECT_EQ(l.opacity, scaled_optical_depth(a, l.scale));
    EXPECT_DOUBLE_EQ(l.js_divergence, js_of(l.opacity, kEven));
    EXPECT_EQ(l.visibility.vis, front_and_back(l.opacity).vis);
    EXPECT_EQ(calls, l.evaluations);
    // The next half step up (if within the bound) is worse than Newton's TF: that is where it stopped.
    const double next = l.scale * std::sqrt(2.0);
    if (next <= kMaxOpacityScale) {
        EXPECT_GT(js_of(scaled_optical_depth(a, next), kEven), n.js_divergence.back());
        EXPECT_EQ(l.evaluations, static_cast<int>(std::lround(2 * std::log2(l.scale))) + 1);
    }
}

TEST(OpacityLevel, AutoKeepsNewtonsTfWhenMoreOpacityHidesMore) {
    const std::vector<float> a{0.3f, 0.3f};  // the front bin already shows more than the back
    const NewtonResult n = optimised(a, kEven);
    const OpacityLevel l = choose_opacity_level(front_and_back, n, kEven, 1.0, kAutoOpacityScale);
    EXPECT_EQ(l.scale, 1.0);
    EXPECT_EQ(l.opacity, a);
    EXPECT_EQ(l.js_divergence, n.js_divergence.back());
    EXPECT_EQ(l.evaluations, 1);  // sqrt(2) was tried and was worse
}

TEST(OpacityLevel, AFixedScaleIsAppliedAndMeasured) {
    const std::vector<float> a{0.3f, 0.3f};
    const NewtonResult n = optimised(a, kEven);
    const OpacityLevel three = choose_opacity_level(front_and_back, n, kEven, 1.0, 3.0);
    EXPECT_EQ(three.scale, 3.0);
    EXPECT_EQ(three.opacity, scaled_optical_depth(a, 3));
    EXPECT_GT(three.js_divergence, n.js_divergence.back());  // worse, and reported as it is
    EXPECT_EQ(three.evaluations, 1);
    const OpacityLevel one = choose_opacity_level(front_and_back, n, kEven, 1.0, 1.0);
    EXPECT_EQ(one.opacity, a);
    EXPECT_EQ(one.evaluations, 0);  // Newton's own visibility is used
}
