#include "compute/attention/image_files.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <stb_image.h>
#include <zlib.h>

#include "engine/io/bytes.hpp"
#include "engine/render/image_io.hpp"
#include "engine/render/text.hpp"
#include "engine/util/atomic_file.hpp"
#include "engine/util/errors.hpp"

namespace vistf::attention {

namespace {

constexpr int kMaxSide = 1 << 15;

void check_size(int w, int h, const std::string& name) {
    if (w < 1 || h < 1 || w > kMaxSide || h > kMaxSide)
        throw InputError(name + ": image size " + std::to_string(w) + " x " + std::to_string(h) + " is outside 1..32768 per side");
}

}  // namespace

namespace {

// More than 1% of the pixels with unequal red, green and blue.
template <class T>
bool channels_differ(const T* px, std::size_t pixels, int n) {
    std::size_t differ = 0;
    for (std::size_t i = 0; i < pixels; ++i) {
        const T* p = px + i * static_cast<std::size_t>(n);
        differ += p[0] != p[1] || p[1] != p[2];
    }
    return differ * 100 > pixels;
}

}  // namespace

Map read_grey_map(const std::filesystem::path& path) {
    bool colour = false;
    return read_grey_map_noting_colour(path, colour);
}

Map read_grey_map_noting_colour(const std::filesystem::path& path, bool& colour_out) {
    const std::string name = path.string();
    const io::Bytes b = io::read_file(path);
    const auto* data = reinterpret_cast<const stbi_uc*>(b.data());
    const int len = static_cast<int>(std::min<std::size_t>(b.size(), INT32_MAX));
    int w = 0, h = 0, n = 0;
    if (!stbi_info_from_memory(data, len, &w, &h, &n)) throw InputError(name + ": cannot read image (" + stbi_failure_reason() + ")");
    check_size(w, h, name);
    Map m(w, h);
    const bool sixteen = stbi_is_16_bit_from_memory(data, len);
    if (sixteen) {
        stbi_us* px = stbi_load_16_from_memory(data, len, &w, &h, &n, 0);
        if (!px) throw InputError(name + ": cannot read image (" + stbi_failure_reason() + ")");
        const int colour = n >= 3 ? 3 : 1;  // alpha is ignored
        for (std::size_t i = 0; i < m.size(); ++i) {
            double s = 0;
            for (int c = 0; c < colour; ++c) s += px[i * static_cast<std::size_t>(n) + static_cast<std::size_t>(c)];
            m.v[i] = s / (65535.0 * colour);
        }
        colour_out = colour == 3 && channels_differ(px, m.size(), n);
        stbi_image_free(px);
    } else {
        stbi_uc* px = stbi_load_from_memory(data, len, &w, &h, &n, 0);
        if (!px) throw InputError(name + ": cannot read image (" + stbi_failure_reason() + ")");
        const int colour = n >= 3 ? 3 : 1;
        for (std::size_t i = 0; i < m.size(); ++i) {
            double s = 0;
            for (int c = 0; c < colour; ++c) s += px[i * static_cast<std::size_t>(n) + static_cast<std::size_t>(c)];
            m.v[i] = s / (255.0 * colour);
        }
        colour_out = colour == 3 && channels_differ(px, m.size(), n);
        stbi_image_free(px);
    }
    return m;
}

RgbImage read_rgb_image(const std::filesystem::path& path) {
    const std::string name = path.string();
    const io::Bytes b = io::read_file(path);
    int w = 0, h = 0, n = 0;
    stbi_uc* px = stbi_load_from_memory(reinterpret_cast<const stbi_uc*>(b.data()), static_cast<int>(std::min<std::size_t>(b.size(), INT32_MAX)), &w, &h, &n, 3);
    if (!px) throw InputError(name + ": cannot read image (" + stbi_failure_reason() + ")");
    RgbImage img;
    try {
        check_size(w, h, name);
    } catch (...) {
        stbi_image_free(px);
        throw;
    }
    img.width = w;
    img.height = h;
    img.rgb.resize(3 * static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
    for (std::size_t i = 0; i < img.rgb.size(); ++i) img.rgb[i] = px[i] / 255.0f;
    stbi_image_free(px);
    return img;
}

void write_grey16_png(const std::filesystem::path& path, const Map& map) {
    // stb writes 8-bit PNGs only, so the 16-bit grey PNG is assembled here with zlib:
    // signature, IHDR, one IDAT (filter 0 on every row), IEND.
    std::vector<std::uint8_t> raw;
    raw.reserve((2 * static_cast<std::size_t>(map.width) + 1) * static_cast<std::size_t>(map.height));
    for (int y = 0; y < map.height; ++y) {
        raw.push_back(0);
        for (int x = 0; x < map.width; ++x) {
            const auto q = static_cast<std::uint16_t>(std::lround(std::clamp(map.at(x, y), 0.0, 1.0) * 65535.0));
            raw.push_back(static_cast<std::uint8_t>(q >> 8));
            raw.push_back(static_cast<std::uint8_t>(q & 0xff));
        }
    }
    uLongf zlen = compressBound(static_cast<uLong>(raw.size()));
    std::vector<std::uint8_t> z(zlen);
    if (compress2(z.data(), &zlen, raw.data(), static_cast<uLong>(raw.size()), 6) != Z_OK) throw Error(ExitCode::failure, "cannot encode PNG " + path.string());
    std::vector<std::byte> png;
    auto put = [&](const void* p, std::size_t n) {
        const auto* b = static_cast<const std::byte*>(p);
        png.insert(png.end(), b, b + n);
    };
    auto be32 = [&](std::uint32_t v) {
        const std::uint8_t b[4] = {static_cast<std::uint8_t>(v >> 24), static_cast<std::uint8_t>(v >> 16), static_cast<std::uint8_t>(v >> 8), static_cast<std::uint8_t>(v)};
        put(b, 4);
    };
    auto chunk = [&](const char* type, const std::uint8_t* data, std::size_t n) {
        be32(static_cast<std::uint32_t>(n));
        const std::size_t start = png.size();
        put(type, 4);
        if (n) put(data, n);
        std::uint32_t crc = 0xffffffffu;  // CRC-32 over type and data (PNG spec, annex D)
        for (std::size_t i = start; i < png.size(); ++i) {
            crc ^= static_cast<std::uint8_t>(png[i]);
            for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
        }
        be32(crc ^ 0xffffffffu);
    };
    const std::uint8_t signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    put(signature, 8);
    const auto w = static_cast<std::uint32_t>(map.width), h = static_cast<std::uint32_t>(map.height);
    const std::uint8_t ihdr[13] = {static_cast<std::uint8_t>(w >> 24), static_cast<std::uint8_t>(w >> 16), static_cast<std::uint8_t>(w >> 8), static_cast<std::uint8_t>(w),
                                   static_cast<std::uint8_t>(h >> 24), static_cast<std::uint8_t>(h >> 16), static_cast<std::uint8_t>(h >> 8), static_cast<std::uint8_t>(h),
                                   16, 0, 0, 0, 0};
    chunk("IHDR", ihdr, 13);
    chunk("IDAT", z.data(), static_cast<std::size_t>(zlen));
    chunk("IEND", nullptr, 0);
    write_file_atomically(path, png);
}

std::array<float, 3> jet(double t) {
    t = std::clamp(t, 0.0, 1.0);
    auto ramp = [](double x) { return static_cast<float>(std::clamp(1.5 - std::abs(x), 0.0, 1.0)); };
    return {ramp(4 * t - 3), ramp(4 * t - 2), ramp(4 * t - 1)};
}

namespace {

double median_of(std::vector<double> v) {
    if (v.empty()) return 0;
    const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    return std::clamp(*mid, 0.0, 0.99);
}

}  // namespace

RgbImage heat_overlay(const RgbImage& stimulus, const Map& map, double opacity) {
    if (stimulus.width != map.width || stimulus.height != map.height)
        throw InputError("overlay: the map is " + std::to_string(map.width) + " x " + std::to_string(map.height) + " but the stimulus is " +
                         std::to_string(stimulus.width) + " x " + std::to_string(stimulus.height));
    RgbImage out = stimulus;
    const double floor = median_of(map.v);
    for (std::size_t i = 0; i < map.size(); ++i) {
        const double m = std::clamp(map.v[i], 0.0, 1.0), a = opacity * std::clamp((m - floor) / (1 - floor), 0.0, 1.0);
        const auto c = jet(m);
        for (int k = 0; k < 3; ++k) out.rgb[3 * i + static_cast<std::size_t>(k)] = static_cast<float>((1 - a) * stimulus.rgb[3 * i + static_cast<std::size_t>(k)] + a * c[static_cast<std::size_t>(k)]);
    }
    return out;
}

std::vector<std::uint8_t> RgbImage::to_rgba8() const {
    std::vector<std::uint8_t> rgba(4 * static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
    for (std::size_t i = 0; i < rgba.size() / 4; ++i) {
        for (std::size_t k = 0; k < 3; ++k) rgba[4 * i + k] = static_cast<std::uint8_t>(std::lround(std::clamp(rgb[3 * i + k], 0.0f, 1.0f) * 255.0f));
        rgba[4 * i + 3] = 255;
    }
    return rgba;
}

void write_rgb_png(const std::filesystem::path& path, const RgbImage& image) {
    write_png(path, static_cast<std::uint32_t>(image.width), static_cast<std::uint32_t>(image.height), image.to_rgba8());
}

RgbImage with_colour_bar(const RgbImage& image, const Map& map, const std::string& title, double opacity) {
    const double floor = median_of(map.v);
    const std::string low = floor > 0.005 ? "median" : "0";
    const int h = image.height, bar_w = std::max(12, h / 24), pad = std::max(6, h / 60);
    const float font = static_cast<float>(std::clamp(h / 28, 10, 24));
    const int label_w = std::max({text_width("max", font), text_width(low, font), 0});
    const int panel = pad + bar_w + pad + label_w + pad;
    RgbaImage out;
    out.width = static_cast<std::uint32_t>(image.width + panel);
    out.height = static_cast<std::uint32_t>(h);
    out.rgba.assign(4 * std::size_t{out.width} * out.height, 1.0f);  // white panel
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < image.width; ++x)
            for (int k = 0; k < 3; ++k)
                out.rgba[4 * (static_cast<std::size_t>(y) * out.width + static_cast<std::size_t>(x)) + static_cast<std::size_t>(k)] =
                    image.rgb[3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) + static_cast<std::size_t>(x)) + static_cast<std::size_t>(k)];
    const int top = pad + static_cast<int>(font) + pad, bottom = h - pad;  // the title above the bar
    for (int y = top; y < bottom; ++y) {
        const double t = bottom - 1 > top ? static_cast<double>(bottom - 1 - y) / (bottom - 1 - top) : 1.0;  // 1 at the top
        const double m = floor + (1 - floor) * t, a = opacity * t;
        const auto c = jet(m);
        for (int x = image.width + pad; x < image.width + pad + bar_w; ++x)
            for (int k = 0; k < 3; ++k)
                out.rgba[4 * (static_cast<std::size_t>(y) * out.width + static_cast<std::size_t>(x)) + static_cast<std::size_t>(k)] =
                    static_cast<float>((1 - a) * 0.5 + a * c[static_cast<std::size_t>(k)]);
    }
    const std::array<float, 3> ink{0.1f, 0.1f, 0.1f};
    const int lx = image.width + pad + bar_w + pad;
    draw_text(out, lx, top, "max", font, ink);
    draw_text(out, lx, bottom - static_cast<int>(font), low, font, ink);
    draw_text(out, std::max(image.width + pad, image.width + panel - pad - text_width(title, font * 0.8f)), pad, title, font * 0.8f, ink);
    RgbImage r;
    r.width = static_cast<int>(out.width);
    r.height = h;
    r.rgb.reserve(3 * std::size_t{out.width} * out.height);
    for (std::size_t i = 0; i < std::size_t{out.width} * out.height; ++i) r.rgb.insert(r.rgb.end(), out.rgba.begin() + static_cast<std::ptrdiff_t>(4 * i), out.rgba.begin() + static_cast<std::ptrdiff_t>(4 * i + 3));
    return r;
}

RgbImage shrunk_to_width(const RgbImage& image, int width) {
    if (width >= image.width || width < 1) return image;
    RgbImage out;
    out.width = width;
    out.height = std::max(1, static_cast<int>(std::lround(static_cast<double>(image.height) * width / image.width)));
    out.rgb.assign(3 * static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height), 0.0f);
    const double sx = static_cast<double>(image.width) / out.width, sy = static_cast<double>(image.height) / out.height;
    for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x) {
            // The source pixels whose centres fall in this pixel's footprint.
            const int x0 = static_cast<int>(x * sx), x1 = std::max(x0 + 1, static_cast<int>((x + 1) * sx));
            const int y0 = static_cast<int>(y * sy), y1 = std::max(y0 + 1, static_cast<int>((y + 1) * sy));
            std::array<double, 3> sum{0, 0, 0};
            for (int v = y0; v < std::min(y1, image.height); ++v)
                for (int u = x0; u < std::min(x1, image.width); ++u)
                    for (std::size_t k = 0; k < 3; ++k) sum[k] += image.rgb[3 * (static_cast<std::size_t>(v) * static_cast<std::size_t>(image.width) + static_cast<std::size_t>(u)) + k];
            const double n = static_cast<double>((std::min(y1, image.height) - y0) * (std::min(x1, image.width) - x0));
            for (std::size_t k = 0; k < 3; ++k)
                out.rgb[3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(out.width) + static_cast<std::size_t>(x)) + k] = static_cast<float>(sum[k] / n);
        }
    return out;
}

RgbImage with_outline(RgbImage image, const Map& outline) {
    for (std::size_t i = 0; i < outline.size() && 3 * i + 2 < image.rgb.size(); ++i)
        if (outline.v[i] > 0) std::fill_n(image.rgb.begin() + static_cast<std::ptrdiff_t>(3 * i), 3, 1.0f);
    return image;
}

}  // namespace vistf::attention
