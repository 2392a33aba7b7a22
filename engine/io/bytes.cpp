#include "engine/io/bytes.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <cerrno>
#include <fstream>
#include <zlib.h>

#include "engine/util/errors.hpp"
#include "engine/util/progress.hpp"

namespace vistf::io {

Bytes read_file(const std::filesystem::path& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        throw InputError(path.string() + ": is a folder, not a file");
    std::ifstream f(path, std::ios::binary);
    if (!f) throw InputError(path.string() + ": cannot open (" + std::strerror(errno) + ")");
    f.seekg(0, std::ios::end);
    const auto size = f.tellg();
    if (size < 0) throw InputError(path.string() + ": cannot determine file size");
    f.seekg(0);
    Bytes b(static_cast<std::size_t>(size));
    if (!b.empty() && !f.read(reinterpret_cast<char*>(b.data()), size))
        throw InputError(path.string() + ": read error");
    return b;
}

bool is_gzip(ByteView b) {
    return b.size() >= 2 && b[0] == std::byte{0x1f} && b[1] == std::byte{0x8b};
}

Bytes inflate(ByteView in, std::size_t max_out, const std::string& name, bool allow_short, const Progress& progress) {
    Bytes out(std::min<std::size_t>(max_out, std::max<std::size_t>(in.size() * 4, 4096)));
    z_stream s{};
    // 15 + 32: accept zlib or gzip headers, detected automatically.
    if (inflateInit2(&s, 15 + 32) != Z_OK) throw InputError(name + ": zlib initialisation failed");
    std::size_t in_pos = 0, produced = 0;
    bool stream_ended = false;
    int rc = Z_OK;
    const std::string stage = "decompressing " + name;
    while (produced < max_out) {
        progress.report(stage, in.empty() ? 1.0 : static_cast<double>(in_pos) / static_cast<double>(in.size()));
        progress.throw_if_cancelled(stage);
        if (produced == out.size()) out.resize(std::min(max_out, out.size() * 2));
        const std::size_t in_chunk = std::min<std::size_t>(in.size() - in_pos, 1u << 30);
        const std::size_t out_chunk = std::min<std::size_t>(out.size() - produced, 1u << 30);
        s.next_in = reinterpret_cast<Bytef*>(const_cast<std::byte*>(in.data() + in_pos));
        s.avail_in = static_cast<uInt>(in_chunk);
        s.next_out = reinterpret_cast<Bytef*>(out.data() + produced);
        s.avail_out = static_cast<uInt>(out_chunk);
        rc = ::inflate(&s, Z_NO_FLUSH);
        in_pos += in_chunk - s.avail_in;
        produced += out_chunk - s.avail_out;
        if (rc == Z_STREAM_END) {
            // Concatenated gzip members are one stream (gzip -c a b); anything else ends it.
            if (in.size() - in_pos >= 2 && is_gzip(in.subspan(in_pos))) {
                inflateReset(&s);
                continue;
            }
            stream_ended = true;
            break;
        }
        if (rc == Z_BUF_ERROR && s.avail_in == 0 && in_pos == in.size() && s.avail_out > 0) break;  // input ran out
        if (rc != Z_OK && rc != Z_BUF_ERROR) {
            const std::string msg = s.msg ? s.msg : "error " + std::to_string(rc);
            inflateEnd(&s);
            throw InputError(name + ": corrupt compressed data (" + msg + ")");
        }
    }
    if (produced == max_out && !stream_ended && in_pos < in.size()) {
        // We have what we need, but the stream's trailer (adler32 / crc32) may follow right
        // after: let zlib read on a little so that a corrupt stream cannot pass as valid.
        std::byte scratch[256];
        s.next_in = reinterpret_cast<Bytef*>(const_cast<std::byte*>(in.data() + in_pos));
        s.avail_in = static_cast<uInt>(std::min<std::size_t>(in.size() - in_pos, 1u << 30));
        s.next_out = reinterpret_cast<Bytef*>(scratch);
        s.avail_out = sizeof scratch;
        rc = ::inflate(&s, Z_NO_FLUSH);
        if (rc == Z_DATA_ERROR || rc == Z_STREAM_ERROR || rc == Z_MEM_ERROR) {
            const std::string msg = s.msg ? s.msg : "error " + std::to_string(rc);
            inflateEnd(&s);
            throw InputError(name + ": corrupt compressed data (" + msg + ")");
        }
    }
    inflateEnd(&s);
    out.resize(produced);
    if (produced < max_out && !stream_ended && !allow_short)
        throw InputError(name + ": compressed data is truncated (stream ends after " + std::to_string(produced) +
                         " of " + std::to_string(max_out) + " bytes)");
    return out;
}

Bytes base64_decode(std::string_view text, const std::string& name) {
    static const auto table = [] {
        std::array<int, 256> t{};
        t.fill(-1);
        const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        for (int i = 0; i < 64; ++i) t[static_cast<unsigned char>(alphabet[i])] = i;
        return t;
    }();
    Bytes out;
    out.reserve(text.size() / 4 * 3);
    std::uint32_t acc = 0;
    int bits = 0;
    bool padding = false;
    for (char c : text) {
        if (c == ' ' || c == '\n' || c == '\r' || c == '\t') continue;
        if (c == '=') { padding = true; continue; }
        const int v = table[static_cast<unsigned char>(c)];
        if (v < 0 || padding) throw InputError(name + ": invalid base64 data");
        acc = (acc << 6) | static_cast<std::uint32_t>(v);
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            out.push_back(static_cast<std::byte>((acc >> bits) & 0xff));
        }
    }
    return out;
}

void swap_bytes(std::span<std::byte> data, std::size_t elem_size) {
    if (elem_size <= 1) return;
    for (std::size_t i = 0; i + elem_size <= data.size(); i += elem_size)
        std::reverse(data.begin() + static_cast<std::ptrdiff_t>(i), data.begin() + static_cast<std::ptrdiff_t>(i + elem_size));
}

}  // namespace vistf::io
