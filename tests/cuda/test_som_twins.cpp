// The CUDA SOM kernels' per-thread bodies (som_bmu_body.hpp, som_online_body.hpp), run on the
// CPU as their grids (grid_twins.hpp), against the C++ references: BMU indices and distances
// exactly, ties to the lowest index; the online steps' weights and BMUs bit for bit. On a real
// CT's features and on synthetic data made to tie. Built and run in every build: no nvcc.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include "tests/cuda/grid_twins.hpp"
#include "tests/cuda/real_features.hpp"
#include "tests/support/paths.hpp"

using namespace vistf;

namespace {

// Where the twin and the reference part, and how often.
void expect_same_bmus(const BmuResult& twin, const BmuResult& ref) {
    ASSERT_EQ(twin.first.size(), ref.first.size());
    std::size_t wrong = 0, first_wrong = 0;
    for (std::size_t s = 0; s < ref.first.size(); ++s)
        if (twin.first[s] != ref.first[s] || twin.second[s] != ref.second[s] || twin.distance2[s] != ref.distance2[s])
            if (wrong++ == 0) first_wrong = s;
    EXPECT_EQ(wrong, 0u) << wrong << " of " << ref.first.size() << " samples differ; the first, sample " << first_wrong << ": twin "
                         << twin.first[first_wrong] << "/" << twin.second[first_wrong] << " d2 " << twin.distance2[first_wrong] << ", reference "
                         << ref.first[first_wrong] << "/" << ref.second[first_wrong] << " d2 " << ref.distance2[first_wrong];
}

void expect_same_weights(const Som& twin, const Som& ref) {
    ASSERT_EQ(twin.weights.size(), ref.weights.size());
    std::size_t wrong = 0, first_wrong = 0;
    for (std::size_t i = 0; i < ref.weights.size(); ++i)
        if (std::memcmp(&twin.weights[i], &ref.weights[i], 4) != 0)
            if (wrong++ == 0) first_wrong = i;
    EXPECT_EQ(wrong, 0u) << wrong << " of " << ref.weights.size() << " weights differ in their bits; the first, [" << first_wrong << "]: twin "
                         << twin.weights[first_wrong] << ", reference " << ref.weights[first_wrong];
}

// train_som's online schedule for one epoch of `count` seeded steps.
OnlineSteps schedule(std::size_t count, int m, std::uint32_t seed) {
    OnlineSteps st;
    std::mt19937 rng(seed);
    const double s0 = std::sqrt(2.0) * m;
    for (std::size_t j = 0; j < count; ++j) {
        const double t = static_cast<double>(j) / static_cast<double>(count);  // of one epoch of 1
        st.sample.push_back(static_cast<std::uint32_t>(rng() % count));
        st.eta.push_back(static_cast<float>(0.1 * std::exp(-t)));
        st.sigma.push_back(static_cast<float>(s0 * std::exp(-t * std::log(s0))));
    }
    return st;
}

std::optional<test::RealSample> real_or_skip() {
    const auto path = test::shared_data("ct/tooth.nrrd");
    auto r = test::real_features(path, 3000);
    if (!r && test::shared_data_required()) ADD_FAILURE() << path << " is missing in CI";
    return r;
}

}  // namespace

TEST(CudaTwinSomBmu, EqualsTheReferenceOnARealCtsFeatures) {
    const auto real = real_or_skip();
    if (!real) GTEST_SKIP() << "../shared/data/ct/tooth.nrrd is absent";
    SomParams p;
    p.size = 24;
    p.epochs = 2;
    const SomTraining trained = train_som(nullptr, real->values, real->count, real->dims, p);  // a map shaped by the data
    expect_same_bmus(test::bmu_grid(trained.som, real->values, real->count), som_bmu_reference(trained.som, real->values, real->count));
}

TEST(CudaTwinSomBmu, BreaksTiesToTheLowestIndexAsTheReference) {
    // Integer-valued weights and samples on a coarse lattice: many neurons at equal distance,
    // and repeated neurons, so first and second are decided by index.
    std::mt19937 rng(5);
    Som som{10, 3, {}};
    for (int i = 0; i < 100 * 3; ++i) som.weights.push_back(static_cast<float>(rng() % 3));
    std::vector<float> samples;
    for (int i = 0; i < 500 * 3; ++i) samples.push_back(static_cast<float>(rng() % 4) - 0.5f * static_cast<float>(i % 2));
    const BmuResult ref = som_bmu_reference(som, samples, 500);
    expect_same_bmus(test::bmu_grid(som, samples, 500), ref);
    std::size_t ties = 0;  // the test means something only if ties occur
    for (std::size_t s = 0; s < 500; ++s)
        if (som_squared_distance(samples.data() + 3 * s, som.neuron(ref.second[s]), 3) == ref.distance2[s]) ++ties;
    EXPECT_GT(ties, 100u);
}

TEST(CudaTwinSomOnline, EqualsTheReferenceBitForBitOnARealCtsFeatures) {
    const auto real = real_or_skip();
    if (!real) GTEST_SKIP() << "../shared/data/ct/tooth.nrrd is absent";
    SomParams p;
    p.size = 16;
    const Som start = initial_som(real->values, real->count, real->dims, p);
    const OnlineSteps steps = schedule(real->count, p.size, 7);
    Som ref = start, twin = start;
    std::vector<std::uint32_t> ref_bmus, twin_bmus;
    som_online_reference(ref, real->values, steps, &ref_bmus);
    test::online_grid(twin, real->values, steps, 3, 32, &twin_bmus);
    EXPECT_EQ(twin_bmus, ref_bmus);
    expect_same_weights(twin, ref);
}

TEST(CudaTwinSomOnline, EqualsTheThreadedReferenceOnALargerMap) {
    // 72^2 = 5184 neurons: the reference searches on several threads (som_online.cpp), the
    // twin over 5 blocks of 64 threads, neither dividing the map.
    std::mt19937 rng(11);
    std::normal_distribution<float> g(0, 1);
    const std::size_t count = 600;
    std::vector<float> samples(count * 7);
    for (auto& v : samples) v = g(rng);
    SomParams p;
    p.size = 72;
    p.init = SomParams::Init::random;
    const Som start = initial_som(samples, count, 7, p);
    const OnlineSteps steps = schedule(count, p.size, 13);
    Som ref = start, twin = start;
    std::vector<std::uint32_t> ref_bmus, twin_bmus;
    som_online_reference(ref, samples, steps, &ref_bmus);
    test::online_grid(twin, samples, steps, 5, 64, &twin_bmus);
    EXPECT_EQ(twin_bmus, ref_bmus);
    expect_same_weights(twin, ref);
}

TEST(CudaTwinSomOnline, TheSharedExpIsAccurate) {
    // kernel_exp_body is the exp of the shader, the reference and the CUDA kernel alike.
    double worst = 0;
    for (float x = -80.0f; x <= 0.0f; x += 0.0137f) worst = std::max(worst, std::abs(kernel_exp_body(x) / std::exp(static_cast<double>(x)) - 1));
    EXPECT_LT(worst, 5e-6);  // 3.7e-6 measured: the polynomial's and float rounding's error
    EXPECT_EQ(kernel_exp(-3.5f), kernel_exp_body(-3.5f));
}
