#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

#include "engine/util/atomic_file.hpp"
#include "engine/util/errors.hpp"
#include "engine/volume/texture_encoding.hpp"
#include "engine/volume/volume_stats.hpp"
#include "tests/support/paths.hpp"

using namespace vistf;

namespace {

template <class T>
Volume make(std::vector<T> values, ScalarType type) {
    Volume v;
    v.dims = {values.size(), 1, 1};
    v.type = type;
    v.data.resize(values.size() * sizeof(T));
    std::memcpy(v.data.data(), values.data(), v.data.size());
    return v;
}

}  // namespace

TEST(VolumeStats, RangeMeanStdAndPercentiles) {
    std::vector<std::uint8_t> vals(100);
    for (int i = 0; i < 100; ++i) vals[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(i);
    const VolumeStats s = compute_stats(make(vals, ScalarType::u8), 10);
    EXPECT_EQ(s.range.min, 0);
    EXPECT_EQ(s.range.max, 99);
    EXPECT_DOUBLE_EQ(s.mean, 49.5);
    EXPECT_NEAR(s.stddev, 28.866, 1e-3);
    EXPECT_NEAR(s.percentiles[2], 49, 1.0);  // median
    EXPECT_EQ(s.at_minimum, 1u);
    std::uint64_t total = 0;
    for (auto c : s.histogram) total += c;
    EXPECT_EQ(total, 100u);
}

TEST(TextureEncoding, U8IsStoredAsIs) {
    const Volume v = make<std::uint8_t>({0, 17, 255}, ScalarType::u8);
    const auto e = choose_texture_encoding(v, value_range(v));
    EXPECT_EQ(e.texel, TextureEncoding::Texel::u8);
    const auto t = encode_texels(v, e);
    EXPECT_EQ(static_cast<int>(t[1]), 17);
}

TEST(TextureEncoding, NarrowIntegersAreLossless) {
    const Volume v = make<std::int16_t>({-1024, 0, 3071}, ScalarType::i16);
    const auto e = choose_texture_encoding(v, value_range(v));
    EXPECT_TRUE(e.lossless);
    const auto t = encode_texels(v, e);
    std::uint16_t q[3];
    std::memcpy(q, t.data(), 6);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(e.value_of_level(q[i]), v.value(static_cast<std::size_t>(i)));
}

TEST(TextureEncoding, FloatsAreQuantisedOverTheRange) {
    const Volume v = make<float>({-1.0f, 0.25f, 3.0f}, ScalarType::f32);
    const auto e = choose_texture_encoding(v, value_range(v));
    EXPECT_FALSE(e.lossless);
    const auto t = encode_texels(v, e);
    std::uint16_t q[3];
    std::memcpy(q, t.data(), 6);
    EXPECT_EQ(q[0], 0);
    EXPECT_EQ(q[2], 65535);
    EXPECT_NEAR(e.value_of_level(q[1]), 0.25, 4.0 / 65535);
}

TEST(AtomicFile, ReplacesWholeOrNotAtAll) {
    const auto dir = test::scratch_dir();
    const auto f = dir / "out.txt";
    write_file_atomically(f, std::string_view("first"));
    write_file_atomically(f, std::string_view("second"));
    std::ifstream in(f);
    std::string s;
    std::getline(in, s);
    EXPECT_EQ(s, "second");
    EXPECT_THROW(write_file_atomically(dir / "missing" / "x.txt", std::string_view("x")), Error);
    // No temporary files are left behind.
    int n = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir)) n += e.is_regular_file();
    EXPECT_EQ(n, 1);
}
