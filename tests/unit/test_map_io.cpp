// 2-D map reading through every .npy header form that NumPy writes (v1 and v2 headers, f4 and
// f8, shapes with and without a trailing comma, extra spaces), and the checked-in map fixtures.
// Written against a dangling view: split() once returned views into a temporary substring,
// which ASan reports as stack-use-after-scope (the suite runs under ASan in CI).
#include <bit>
#include <cstring>
#include <fstream>

#include <gtest/gtest.h>

#include "engine/io/map_io.hpp"
#include "engine/util/errors.hpp"
#include "tests/support/paths.hpp"

using namespace vistf;

namespace {

/// m(x, y) = x + 10 y on `cols` x `rows`, as NumPy would save it.
io::Bytes npy_bytes(int version, bool f8, const std::string& shape, int rows, int cols) {
    std::string header = "{'descr': '" + std::string(f8 ? "<f8" : "<f4") + "', 'fortran_order': False, 'shape': " + shape + ", }";
    const std::size_t prefix = version == 1 ? 10 : 12;
    header.append((64 - (prefix + header.size() + 1) % 64) % 64, ' ');
    header += '\n';
    io::Bytes b;
    auto put = [&b](const void* p, std::size_t n) {
        const auto* c = static_cast<const std::byte*>(p);
        b.insert(b.end(), c, c + n);
    };
    put("\x93NUMPY", 6);
    const unsigned char ver[2] = {static_cast<unsigned char>(version), 0};
    put(ver, 2);
    static_assert(std::endian::native == std::endian::little);
    if (version == 1) {
        const auto n = static_cast<std::uint16_t>(header.size());
        put(&n, 2);
    } else {
        const auto n = static_cast<std::uint32_t>(header.size());
        put(&n, 4);
    }
    put(header.data(), header.size());
    for (int y = 0; y < rows; ++y)
        for (int x = 0; x < cols; ++x) {
            const double v = x + 10 * y;
            if (f8) put(&v, 8);
            else {
                const auto f = static_cast<float>(v);
                put(&f, 4);
            }
        }
    return b;
}

void expect_ramp(const io::Map2D& m, int rows, int cols) {
    ASSERT_EQ(m.width, cols);
    ASSERT_EQ(m.height, rows);
    for (int y = 0; y < rows; ++y)
        for (int x = 0; x < cols; ++x) ASSERT_EQ(m.values[static_cast<std::size_t>(y * cols + x)], static_cast<float>(x + 10 * y));
}

}  // namespace

TEST(MapIo, NpyEveryHeaderForm) {
    const auto dir = test::scratch_dir();
    for (int version : {1, 2})
        for (bool f8 : {false, true})
            for (const std::string shape : {"(3, 5)", "(3,5)", "(3, 5,)", "( 3 ,  5 )", "(3,5 ,)"}) {
                SCOPED_TRACE("v" + std::to_string(version) + (f8 ? " f8 " : " f4 ") + shape);
                const io::Bytes b = npy_bytes(version, f8, shape, 3, 5);
                expect_ramp(io::parse_npy(b, "mem.npy"), 3, 5);
                const auto file = dir / "m.npy";
                std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
                expect_ramp(io::read_map(file), 3, 5);
            }
}

TEST(MapIo, NpyWrittenByUsReadsBack) {
    const auto file = test::scratch_dir() / "w.npy";
    io::Map2D m{5, 3, {}};
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x) m.values.push_back(static_cast<float>(x + 10 * y));
    io::write_npy(file, m);
    expect_ramp(io::read_map(file), 3, 5);
}

TEST(MapIo, CheckedInFixtures) {
    expect_ramp(io::read_map(test::corpus("good/map_v1_f4.npy")), 3, 4);
    expect_ramp(io::read_map(test::corpus("good/map_v2_f8.npy")), 3, 4);
    expect_ramp(io::read_map(test::corpus("good/map.csv")), 3, 4);
}

TEST(MapIo, NpyBadShapesAreInputErrors) {
    for (const std::string shape : {"(15,)", "(3, 5, 1)", "(3, x)", "3, 5", "(0, 5)", "(-3, 5)"}) {
        SCOPED_TRACE(shape);
        EXPECT_THROW(io::parse_npy(npy_bytes(1, false, shape, 3, 5), "mem.npy"), InputError);
    }
    io::Bytes cut = npy_bytes(2, true, "(3, 5)", 3, 5);
    cut.resize(cut.size() - 1);
    EXPECT_THROW(io::parse_npy(cut, "mem.npy"), InputError);
}
