#include "engine/io/nifti_writer.hpp"

#include <bit>
#include <cstring>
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
        // The orientation it was read with, as an sform (code 1: scanner) in RAS+ mm; the
        // qform stays unset. Without one, neither is set: no orientation is claimed.
        put<std::int16_t>(b, 254, 1);
        for (int row = 0; row < 3; ++row)
            for (int j = 0; j < 3; ++j)
                put<float>(b, 280 + 4 * (4 * row + j), static_cast<float>((*v.patient_axes)[static_cast<std::size_t>(j)][static_cast<std::size_t>(row)] * v.spacing[static_cast<std::size_t>(j)]));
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
