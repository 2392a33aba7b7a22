#include "engine/io/map_io.hpp"

#include <cmath>
#include <cstring>
#include <sstream>

#include <stb_image.h>

#include "engine/util/atomic_file.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"

namespace vistf::io {

namespace {

constexpr int kMaxSide = 1 << 15;

void check_size(long long w, long long h, const std::string& name) {
    if (w < 1 || h < 1 || w > kMaxSide || h > kMaxSide)
        throw InputError(name + ": map size " + std::to_string(w) + " x " + std::to_string(h) + " is outside 1..32768 per side");
}

}  // namespace

Map2D parse_npy(ByteView b, const std::string& name) {
    if (b.size() < 10 || as_text(b.subspan(0, 6)) != "\x93NUMPY") throw InputError(name + ": not a .npy file (bad magic)");
    const int major = static_cast<int>(b[6]);
    std::size_t header_len, offset;
    if (major == 1) { header_len = static_cast<std::size_t>(b[8]) | static_cast<std::size_t>(b[9]) << 8; offset = 10; }
    else if (major == 2 || major == 3) {
        if (b.size() < 12) throw InputError(name + ": truncated .npy header");
        header_len = load_le<std::uint32_t>(b.data() + 8);
        offset = 12;
    } else throw InputError(name + ": unsupported .npy version " + std::to_string(major));
    if (header_len > b.size() - offset) throw InputError(name + ": truncated .npy header");
    const std::string header(as_text(b.subspan(offset, header_len)));
    auto field = [&](const std::string& key) {
        const auto k = header.find("'" + key + "'");
        if (k == std::string::npos) throw InputError(name + ": .npy header has no '" + key + "'");
        return header.substr(header.find(':', k) + 1);
    };
    const std::string descr = field("descr");
    const bool f4 = descr.find("'<f4'") != std::string::npos, f8 = descr.find("'<f8'") != std::string::npos;
    if (!f4 && !f8) throw InputError(name + ": .npy dtype must be little-endian float32 or float64 ('<f4', '<f8')");
    const std::string fortran_order = field("fortran_order");
    if (text::trim(fortran_order).substr(0, 4) != "Fals") throw InputError(name + ": Fortran-ordered .npy is not supported");
    const std::string shape = field("shape");
    const auto open = shape.find('('), close = shape.find(')');
    if (open == std::string::npos || close == std::string::npos) throw InputError(name + ": malformed .npy shape");
    // Named: split() returns views into it, which must outlive the parse below.
    const std::string shape_list = shape.substr(open + 1, close - open - 1);
    const auto dims = text::split(shape_list, ", ");
    if (dims.size() != 2) throw InputError(name + ": .npy map must be 2-D, got shape (" + shape_list + ")");
    const auto h = text::parse_int(dims[0]), w = text::parse_int(dims[1]);
    if (!h || !w) throw InputError(name + ": malformed .npy shape");
    check_size(*w, *h, name);
    Map2D m{static_cast<int>(*w), static_cast<int>(*h), {}};
    const std::size_t count = static_cast<std::size_t>(*w) * static_cast<std::size_t>(*h), elem = f4 ? 4 : 8;
    const std::size_t data = offset + header_len;
    if (b.size() - data < count * elem) throw InputError(name + ": .npy data is truncated");
    m.values.resize(count);
    for (std::size_t i = 0; i < count; ++i)
        m.values[i] = f4 ? load_le<float>(b.data() + data + 4 * i) : static_cast<float>(load_le<double>(b.data() + data + 8 * i));
    return m;
}

Map2D parse_csv_map(std::string_view t, const std::string& name) {
    Map2D m;
    text::for_each_content_line(t, [&](std::size_t line_no, std::string_view line) {
        const auto cells = text::split(line, ", \t;");
        if (m.width == 0) m.width = static_cast<int>(cells.size());
        if (static_cast<int>(cells.size()) != m.width)
            throw InputError(name + ": line " + std::to_string(line_no) + " has " + std::to_string(cells.size()) + " values, expected " + std::to_string(m.width));
        for (auto c : cells) {
            const std::string lc = text::lower(c);
            if (lc == "nan") { m.values.push_back(NAN); continue; }
            const auto v = text::parse_double(c);
            if (!v) throw InputError(name + ": line " + std::to_string(line_no) + ": \"" + std::string(c.substr(0, 20)) + "\" is not a number");
            m.values.push_back(static_cast<float>(*v));
        }
        ++m.height;
        check_size(m.width, m.height, name);
    });
    if (m.height == 0) throw InputError(name + ": no values");
    return m;
}

Map2D read_map(const std::filesystem::path& path) {
    const std::string name = path.string();
    const Bytes b = read_file(path);
    const std::string ext = text::lower(path.extension().string());
    if (ext == ".npy") return parse_npy(b, name);
    if (ext == ".csv" || ext == ".txt") return parse_csv_map(as_text(b), name);
    if (ext == ".png") {
        int w = 0, h = 0, n = 0;
        stbi_us* data = stbi_load_16_from_memory(reinterpret_cast<const stbi_uc*>(b.data()), static_cast<int>(b.size()), &w, &h, &n, 1);
        if (!data) throw InputError(name + ": cannot read PNG (" + stbi_failure_reason() + ")");
        Map2D m{w, h, std::vector<float>(static_cast<std::size_t>(w) * static_cast<std::size_t>(h))};
        for (std::size_t i = 0; i < m.values.size(); ++i) m.values[i] = data[i] / 65535.0f;
        stbi_image_free(data);
        return m;
    }
    throw InputError(name + ": unknown map format (use a 16-bit grey .png, a float .csv or a .npy)");
}

void write_npy(const std::filesystem::path& path, const Map2D& m) {
    std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" + std::to_string(m.height) + ", " + std::to_string(m.width) + "), }";
    while ((10 + header.size() + 1) % 64 != 0) header += ' ';
    header += '\n';
    std::string out = "\x93NUMPY";
    out += '\x01';
    out += '\x00';
    out += static_cast<char>(header.size() & 0xff);
    out += static_cast<char>(header.size() >> 8);
    out += header;
    out.append(reinterpret_cast<const char*>(m.values.data()), m.values.size() * sizeof(float));
    write_file_atomically(path, out);
}

void write_label_csv(const std::filesystem::path& path, int width, int height, const std::vector<int>& labels) {
    std::ostringstream s;
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) s << (x ? "," : "") << labels[static_cast<std::size_t>(y) * width + x];
        s << '\n';
    }
    write_file_atomically(path, s.str());
}

}  // namespace vistf::io
