// The host side of the visibility-driven TF: JS divergence, target visibility, and the
// Newton step's gradient against finite differences on an observer where the thesis's
// independence assumption holds exactly (vis_i = alpha_i e_i, e fixed).
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "compute/autotf/optimize.hpp"
#include "compute/autotf/target.hpp"
#include "compute/visibility/visibility.hpp"

using namespace vistf;

TEST(JsDivergence, IsZeroForEqualAndOneForDisjoint) {
    const std::vector<double> a{0.2, 0.3, 0.5, 0}, b{0, 0, 0, 1};
    EXPECT_NEAR(js_divergence(a, a), 0.0, 1e-15);
    EXPECT_NEAR(js_divergence(a, b), 1.0, 1e-12);
    const std::vector<double> c{0.25, 0.25, 0.25, 0.25};
    EXPECT_NEAR(js_divergence(a, c), js_divergence(c, a), 1e-15);
    EXPECT_GT(js_divergence(a, c), 0.0);
}

TEST(TargetVisibility, ThresholdPriorAndStrategies) {
    // 4 intensity bins x 2 gradient bins.
    const std::vector<double> occ{1000, 10, 200, 0.5, 50, 30, 0, 5};
    TargetParams tp;
    tp.threshold = 0.005;  // bins under 0.005 x 1295.5 = 6.5 voxels get q = 0
    const auto q = target_visibility(occ, 4, tp);
    double sum = 0;
    for (double x : q) sum += x;
    EXPECT_NEAR(sum, 1.0, 1e-12);
    EXPECT_EQ(q[3], 0.0);
    EXPECT_EQ(q[6], 0.0);
    EXPECT_EQ(q[7], 0.0);
    EXPECT_GT(q[1], 0.0);
    // Self-information x intensity: a rare bright bin beats a common dark one.
    EXPECT_GT(q[2], q[0]);
    // The prior moves the mass towards int_u.
    tp.prior_intensity = 0;
    tp.prior_sigma = 0.8;
    const auto qp = target_visibility(occ, 4, tp);
    EXPECT_GT(qp[0] + qp[4], q[0] + q[4]);
    tp.prior_intensity.reset();
    tp.strategy = TargetStrategy::occ_gmag;
    const auto qo = target_visibility(occ, 4, tp);
    EXPECT_GT(qo[4] / qo[0], occ[4] / occ[0]);  // gradient row weighted up
    EXPECT_FALSE(parse_target_strategy("nope"));
}

namespace {

// An observer where vis_i = alpha_i e_i with e fixed: the independence assumption exactly.
VisibilityBins independent(const std::vector<float>& alpha, const std::vector<double>& e) {
    VisibilityBins v;
    v.intensity_bins = static_cast<std::uint32_t>(alpha.size());
    v.gradient_bins = 1;
    v.e = e;
    v.vis.resize(alpha.size());
    for (std::size_t i = 0; i < alpha.size(); ++i) v.vis[i] = alpha[i] * e[i];
    return v;
}

}  // namespace

TEST(NewtonStep, GradientMatchesFiniteDifferencesUnderIndependence) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0.1, 1.0);
    const std::size_t n = 32;
    std::vector<double> e(n), q(n);
    std::vector<float> alpha(n);
    double qs = 0;
    for (std::size_t i = 0; i < n; ++i) { e[i] = 100 * u(rng); q[i] = u(rng); qs += q[i]; alpha[i] = static_cast<float>(0.3 * u(rng)); }
    for (double& x : q) x /= qs;
    std::vector<double> g, h;
    js_gradient(independent(alpha, e), q, g, h);
    for (std::size_t i : {0u, 7u, 19u}) {
        const float eps = 1e-4f;
        std::vector<float> up = alpha, down = alpha;
        up[i] += eps;
        down[i] -= eps;
        const double fd = (js_divergence(independent(up, e).distribution(), q) - js_divergence(independent(down, e).distribution(), q)) / (2 * eps);
        // The diagonal approximation drops the normalisation coupling to the other bins, so
        // only sign and scale are expected to agree (issue 5).
        EXPECT_EQ(fd > 0, g[i] > 0) << "bin " << i << ": fd " << fd << " analytic " << g[i];
        EXPECT_GT(std::fabs(g[i]), 0.3 * std::fabs(fd)) << "bin " << i;
        EXPECT_LT(std::fabs(g[i]), 3.0 * std::fabs(fd)) << "bin " << i;
        EXPECT_GT(h[i], 0.0);
    }
}

TEST(NewtonStep, ConvergesOnTheIndependentModel) {
    const std::size_t n = 16;
    std::vector<double> e(n, 50.0), q(n, 0.0);
    for (std::size_t i = 4; i < 12; ++i) q[i] = (i + 1.0);
    double s = 0;
    for (double x : q) s += x;
    for (double& x : q) x /= s;
    NewtonParams np;
    np.step = 0.3;
    np.iterations = 20;
    const auto r = optimize_opacity([&](const std::vector<float>& a) { return independent(a, e); }, std::vector<float>(n, 0.1f), q, 1.0, np);
    for (std::size_t k = 1; k < r.js_divergence.size(); ++k) EXPECT_LE(r.js_divergence[k], r.js_divergence[k - 1] + 1e-12);
    EXPECT_LT(r.js_divergence.back(), 0.01);
    for (std::size_t i = 0; i < n; ++i) {
        if (q[i] == 0) {
            EXPECT_EQ(r.final_visibility.vis[i], 0.0) << "bin " << i << " has no target but is visible";
        }
    }
}

TEST(VisibilityRays, TheBudgetCapsRaysPerSideAt256UnlessAsked) {
    // One ray per voxel column up to the budget; an explicit count wins.
    auto rays = [](std::size_t nx, std::uint32_t asked) {
        Volume v;
        v.dims = {nx, 4, 4};
        v.type = ScalarType::u8;
        v.data.assign(nx * 16, std::byte{7});
        VisibilityParams vp;
        vp.image = asked;
        return visibility_params(prepare_volume(v), vp).front().image[0];
    };
    EXPECT_EQ(rays(100, 0), 100u);
    EXPECT_EQ(rays(300, 0), kDefaultRaysPerSide);
    EXPECT_EQ(kDefaultRaysPerSide, 256u);
    EXPECT_EQ(rays(300, 400), 400u);
}
