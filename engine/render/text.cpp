#include "engine/render/text.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <mutex>
#include <vector>

#include <stb_truetype.h>

namespace vistf {

namespace {

struct Font {
    std::vector<unsigned char> data;
    stbtt_fontinfo info{};
    bool ok = false;
};

const Font& font() {
    static Font f;
    static std::once_flag once;
    std::call_once(once, [] {
        const char* env = std::getenv("VISTF_FONT");
        for (const char* path : {env, "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"}) {
            if (!path || !*path) continue;
            std::ifstream in(path, std::ios::binary);
            std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
            if (bytes.empty()) continue;
            f.data = std::move(bytes);
            const int offset = stbtt_GetFontOffsetForIndex(f.data.data(), 0);
            if (offset >= 0 && stbtt_InitFont(&f.info, f.data.data(), offset)) {
                f.ok = true;
                return;
            }
        }
    });
    return f;
}

// UTF-8 to code points; a malformed byte becomes U+FFFD.
std::vector<int> code_points(std::string_view s) {
    std::vector<int> out;
    for (std::size_t i = 0; i < s.size();) {
        const auto c = static_cast<unsigned char>(s[i]);
        const int n = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
        if (n == 0 || i + n > s.size()) {
            out.push_back(0xFFFD);
            ++i;
            continue;
        }
        int cp = n == 1 ? c : c & (0x7F >> n);
        for (int k = 1; k < n; ++k) cp = (cp << 6) | (static_cast<unsigned char>(s[i + k]) & 0x3F);
        out.push_back(cp);
        i += static_cast<std::size_t>(n);
    }
    return out;
}

void blend(RgbaImage& im, int x, int y, std::array<float, 3> rgb, float a) {
    if (x < 0 || y < 0 || x >= static_cast<int>(im.width) || y >= static_cast<int>(im.height) || a <= 0) return;
    float* p = im.rgba.data() + 4 * (static_cast<std::size_t>(y) * im.width + static_cast<std::size_t>(x));
    for (int k = 0; k < 3; ++k) p[k] = p[k] * (1 - a) + rgb[static_cast<std::size_t>(k)] * a;
}

// How far the pen moves past code point i of `cps`: its advance and the kerning to the next.
float advance(const Font& f, const std::vector<int>& cps, std::size_t i, float scale) {
    int adv = 0, bearing = 0;
    stbtt_GetCodepointHMetrics(&f.info, cps[i], &adv, &bearing);
    const int kern = i + 1 < cps.size() ? stbtt_GetCodepointKernAdvance(&f.info, cps[i], cps[i + 1]) : 0;
    return scale * static_cast<float>(adv + kern);
}

// The font's ascent and full line height at `scale`, in pixels.
std::array<int, 2> line_metrics(const Font& f, float scale) {
    int ascent = 0, descent = 0, gap = 0;
    stbtt_GetFontVMetrics(&f.info, &ascent, &descent, &gap);
    return {static_cast<int>(std::lround(ascent * scale)), static_cast<int>(std::ceil((ascent - descent) * scale))};
}

}  // namespace

bool has_font() { return font().ok; }

int text_width(std::string_view text, float pixels) {
    const Font& f = font();
    if (!f.ok) return 0;
    const float scale = stbtt_ScaleForPixelHeight(&f.info, pixels);
    float w = 0;
    const std::vector<int> cps = code_points(text);
    for (std::size_t i = 0; i < cps.size(); ++i) w += advance(f, cps, i, scale);
    return static_cast<int>(std::ceil(w));
}

void draw_text(RgbaImage& image, int x, int y, std::string_view text, float pixels, std::array<float, 3> rgb) {
    const Font& f = font();
    if (!f.ok || text.empty()) return;
    const float scale = stbtt_ScaleForPixelHeight(&f.info, pixels);
    const int baseline = y + line_metrics(f, scale)[0];
    float pen = static_cast<float>(x);
    const std::vector<int> cps = code_points(text);
    for (std::size_t i = 0; i < cps.size(); ++i) {
        int w = 0, h = 0, xoff = 0, yoff = 0;
        unsigned char* bitmap = stbtt_GetCodepointBitmap(&f.info, scale, scale, cps[i], &w, &h, &xoff, &yoff);
        const int gx = static_cast<int>(std::lround(pen)) + xoff, gy = baseline + yoff;
        for (int yy = 0; yy < h; ++yy)
            for (int xx = 0; xx < w; ++xx) blend(image, gx + xx, gy + yy, rgb, bitmap[yy * w + xx] / 255.0f);
        stbtt_FreeBitmap(bitmap, nullptr);
        pen += advance(f, cps, i, scale);
    }
}

void draw_label(RgbaImage& image, int x, int y, std::string_view text, float pixels, std::array<float, 3> rgb) {
    const Font& f = font();
    if (!f.ok || text.empty()) return;
    const int pad = std::max(1, static_cast<int>(pixels / 6));
    const int box_w = text_width(text, pixels) + 2 * pad, box_h = line_metrics(f, stbtt_ScaleForPixelHeight(&f.info, pixels))[1] + 2 * pad;
    for (int yy = 0; yy < box_h; ++yy)
        for (int xx = 0; xx < box_w; ++xx) blend(image, x + xx, y + yy, {0, 0, 0}, 0.55f);
    draw_text(image, x + pad, y + pad, text, pixels, rgb);
}

}  // namespace vistf
