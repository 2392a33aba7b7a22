#include "engine/io/nifti_writer.hpp"

#include <bit>
#include <cmath>
#include <cstring>
#include <optional>
#include <zlib.h>

#include "engine/util/atomic_file.hpp"
#include "engine/util/errors.hpp"

namespace vistf::io {

namespace {

std::int16_t datatype(ScalarType t) {
    switch (t) {
        case ScalarType::u8: return 2;
        case ScalarType::i16: return 4;
        case ScalarType::i32: return 8;
        case ScalarType::f32: return 16;
        case ScalarType::f64: return 64;
        case ScalarType::i8: return 256;
        case ScalarType::u16: return 512;
        case ScalarType::u32: return 768;
    }
    return 0;
}

template <class T>
void put(std::vector<std::byte>& b, std::size_t at, T v) {
    std::memcpy(b.data() + at, &v, sizeof v);
}

// The qform's quaternion (b, c, d) and qfac of the rotation whose columns are `axes` (unit
// vectors, RAS+), as nifti1_io's nifti_mat44_to_quatern computes it: a left-handed grid flips
// its third column (qfac -1) first. nullopt when the axes are not orthonormal (a sheared
// sform), which a qform cannot hold.
struct Quaternion {
    double b, c, d, qfac;
};
std::optional<Quaternion> quaternion_of(const std::array<std::array<double, 3>, 3>& axes) {
    double r[3][3];  // [row][column]
    for (int j = 0; j < 3; ++j)
        for (int row = 0; row < 3; ++row) r[row][j] = axes[static_cast<std::size_t>(j)][static_cast<std::size_t>(row)];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            const double dot = r[0][i] * r[0][j] + r[1][i] * r[1][j] + r[2][i] * r[2][j];
            if (std::fabs(dot - (i == j ? 1.0 : 0.0)) > 1e-4) return std::nullopt;
        }
    const double det = r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1]) - r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0]) +
                       r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]);
    const double qfac = det < 0 ? -1 : 1;
    for (auto& row : r) row[2] *= qfac;
    double a = r[0][0] + r[1][1] + r[2][2] + 1, b, c, d;
    if (a > 0.5) {
        a = 0.5 * std::sqrt(a);
        b = 0.25 * (r[2][1] - r[1][2]) / a;
        c = 0.25 * (r[0][2] - r[2][0]) / a;
        d = 0.25 * (r[1][0] - r[0][1]) / a;
    } else {
        const double xd = 1 + r[0][0] - (r[1][1] + r[2][2]), yd = 1 + r[1][1] - (r[0][0] + r[2][2]), zd = 1 + r[2][2] - (r[0][0] + r[1][1]);
        if (xd > 1) {
            b = 0.5 * std::sqrt(xd);
            c = 0.25 * (r[0][1] + r[1][0]) / b;
            d = 0.25 * (r[0][2] + r[2][0]) / b;
            a = 0.25 * (r[2][1] - r[1][2]) / b;
        } else if (yd > 1) {
            c = 0.5 * std::sqrt(yd);
            b = 0.25 * (r[0][1] + r[1][0]) / c;
            d = 0.25 * (r[1][2] + r[2][1]) / c;
            a = 0.25 * (r[0][2] - r[2][0]) / c;
        } else {
            d = 0.5 * std::sqrt(zd);
            b = 0.25 * (r[0][2] + r[2][0]) / d;
            c = 0.25 * (r[1][2] + r[2][1]) / d;
            a = 0.25 * (r[1][0] - r[0][1]) / d;
        }
        if (a < 0) {  // the same rotation, with a >= 0 as the header assumes
            b = -b;
            c = -c;
            d = -d;
        }
    }
    return Quaternion{b, c, d, qfac};
}

std::vector<std::byte> gzip(const std::vector<std::byte>& in, const std::filesystem::path& path) {
    z_stream z{};
    if (deflateInit2(&z, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) throw Error(ExitCode::failure, path.string() + ": cannot start gzip");
    std::vector<std::byte> out(deflateBound(&z, static_cast<uLong>(in.size())) + 64);
    z.next_in = reinterpret_cast<Bytef*>(const_cast<std::byte*>(in.data()));
    z.avail_in = static_cast<uInt>(in.size());
    z.next_out = reinterpret_cast<Bytef*>(out.data());
    z.avail_out = static_cast<uInt>(out.size());
    const int rc = deflate(&z, Z_FINISH);
    out.resize(z.total_out);
    deflateEnd(&z);
    if (rc != Z_STREAM_END) throw Error(ExitCode::failure, path.string() + ": gzip failed");
    return out;
}

}  // namespace

void write_nifti(const std::filesystem::path& path, const Volume& v) {
    static_assert(std::endian::native == std::endian::little, "the writer stores native order and declares it little-endian");
    if (v.byte_count() > 0xffffffffull) throw InputError(path.string() + ": volumes over 4 GiB are not written");
    std::vector<std::byte> b(352, std::byte{0});
    put<std::int32_t>(b, 0, 348);
    put<std::int16_t>(b, 40, 3);
    for (int k = 0; k < 3; ++k) put<std::int16_t>(b, 42 + 2 * k, static_cast<std::int16_t>(v.dims[k]));
    for (int k = 3; k < 8; ++k) put<std::int16_t>(b, 42 + 2 * k, 1);
    put<std::int16_t>(b, 70, datatype(v.type));
    put<std::int16_t>(b, 72, static_cast<std::int16_t>(8 * scalar_size(v.type)));
    put<float>(b, 76, 1.0f);  // qfac
    for (int k = 0; k < 3; ++k) put<float>(b, 80 + 4 * k, static_cast<float>(v.spacing[k]));
    put<float>(b, 108, 352.0f);  // vox_offset
    put<float>(b, 112, 1.0f);    // scl_slope
    b[123] = std::byte{2};       // xyzt_units: mm
    if (v.patient_axes) {
        // The grid as it was read, in RAS+ mm: voxel (x, y, z) at origin + sum_j index_j *
        // spacing_j * patient_axes[j] (Volume::origin; 0 when the file gave none). As an sform
        // (code 1: scanner), and as a qform too where the axes are orthonormal, so readers
        // that take the qform see the same affine. Without axes neither is set: no
        // orientation is claimed.
        const std::array<double, 3> origin = v.origin.value_or(std::array<double, 3>{0, 0, 0});
        put<std::int16_t>(b, 254, 1);
        for (int row = 0; row < 3; ++row) {
            for (int j = 0; j < 3; ++j)
                put<float>(b, 280 + 4 * (4 * row + j), static_cast<float>((*v.patient_axes)[static_cast<std::size_t>(j)][static_cast<std::size_t>(row)] * v.spacing[static_cast<std::size_t>(j)]));
            put<float>(b, 280 + 4 * (4 * row + 3), static_cast<float>(origin[static_cast<std::size_t>(row)]));
        }
        if (const auto q = quaternion_of(*v.patient_axes)) {
            put<std::int16_t>(b, 252, 1);
            put<float>(b, 76, static_cast<float>(q->qfac));
            put<float>(b, 256, static_cast<float>(q->b));
            put<float>(b, 260, static_cast<float>(q->c));
            put<float>(b, 264, static_cast<float>(q->d));
            for (int k = 0; k < 3; ++k) put<float>(b, 268 + 4 * k, static_cast<float>(origin[static_cast<std::size_t>(k)]));
        }
    }
    std::memcpy(b.data() + 344, "n+1\0", 4);
    if (v.dims[0] > 32767 || v.dims[1] > 32767 || v.dims[2] > 32767) throw InputError(path.string() + ": NIfTI-1 dims are at most 32767");
    b.insert(b.end(), v.data.begin(), v.data.end());
    const std::string name = path.filename().string();
    const bool gz = name.size() > 3 && name.ends_with(".gz");
    if (gz) b = gzip(b, path);
    write_file_atomically(path, std::span<const std::byte>(b));
}

}  // namespace vistf::io
