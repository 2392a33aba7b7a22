#include "engine/render/image_io.hpp"

#include <algorithm>

#include <stb_image.h>
#include <stb_image_write.h>

#include "engine/render/text.hpp"
#include "engine/util/atomic_file.hpp"
#include "engine/util/errors.hpp"

namespace vistf {

void write_png(const std::filesystem::path& path, std::uint32_t width, std::uint32_t height, const std::vector<std::uint8_t>& rgba) {
    std::vector<std::byte> encoded;
    auto sink = [](void* ctx, void* data, int size) {
        auto* out = static_cast<std::vector<std::byte>*>(ctx);
        const auto* b = static_cast<const std::byte*>(data);
        out->insert(out->end(), b, b + size);
    };
    if (!stbi_write_png_to_func(sink, &encoded, static_cast<int>(width), static_cast<int>(height), 4, rgba.data(), static_cast<int>(4 * width)))
        throw Error(ExitCode::failure, "cannot encode PNG " + path.string());
    write_file_atomically(path, encoded);
}

void write_png(const std::filesystem::path& path, const RgbaImage& image) { write_png(path, image.width, image.height, image.to_rgba8()); }

RgbaImage contact_sheet(const std::vector<RgbaImage>& images, std::uint32_t columns, std::uint32_t gap, std::array<float, 4> border,
                        const std::vector<std::string>& labels) {
    if (images.empty()) return {};
    const std::uint32_t w = images[0].width, h = images[0].height;
    const std::uint32_t cols = std::min<std::uint32_t>(columns, static_cast<std::uint32_t>(images.size()));
    const std::uint32_t rows = static_cast<std::uint32_t>((images.size() + cols - 1) / cols);
    RgbaImage sheet;
    sheet.width = cols * w + (cols + 1) * gap;
    sheet.height = rows * h + (rows + 1) * gap;
    sheet.rgba.resize(4 * std::size_t{sheet.width} * sheet.height);
    for (std::size_t i = 0; i < sheet.rgba.size(); ++i) sheet.rgba[i] = border[i % 4];
    for (std::size_t k = 0; k < images.size(); ++k) {
        const std::uint32_t x0 = gap + static_cast<std::uint32_t>(k % cols) * (w + gap), y0 = gap + static_cast<std::uint32_t>(k / cols) * (h + gap);
        for (std::uint32_t y = 0; y < h; ++y)
            std::copy_n(images[k].rgba.begin() + 4 * std::size_t{w} * y, 4 * w, sheet.rgba.begin() + 4 * (x0 + std::size_t{sheet.width} * (y0 + y)));
        if (k < labels.size()) {
            // About a twelfth of the tile's height, 11 to 20 pixels, kept inside the tile.
            const float px = std::clamp(h / 12.0f, 11.0f, 20.0f);
            RgbaImage tile;
            tile.width = w;
            tile.height = h;
            tile.rgba.assign(images[k].rgba.begin(), images[k].rgba.end());
            draw_label(tile, 2, 2, labels[k], px);
            for (std::uint32_t y = 0; y < h; ++y)
                std::copy_n(tile.rgba.begin() + 4 * std::size_t{w} * y, 4 * w, sheet.rgba.begin() + 4 * (x0 + std::size_t{sheet.width} * (y0 + y)));
        }
    }
    return sheet;
}

RgbaImage labelled_sheet(const std::vector<RgbaImage>& images, std::uint32_t columns, const std::vector<std::string>& labels) {
    return contact_sheet(images, columns, 4, {0.15f, 0.15f, 0.15f, 1.0f}, labels);
}

std::vector<std::uint8_t> read_png_rgba(const std::filesystem::path& path, std::uint32_t& width, std::uint32_t& height) {
    int w = 0, h = 0, n = 0;
    unsigned char* data = stbi_load(path.c_str(), &w, &h, &n, 4);
    if (!data) throw InputError(path.string() + ": cannot read PNG (" + stbi_failure_reason() + ")");
    std::vector<std::uint8_t> out(data, data + 4 * std::size_t(w) * std::size_t(h));
    stbi_image_free(data);
    width = static_cast<std::uint32_t>(w);
    height = static_cast<std::uint32_t>(h);
    return out;
}

}  // namespace vistf
