#pragma once
// Rendered images to PNG (8-bit RGBA via stb_image_write), and contact sheets.
#include <filesystem>
#include <string>
#include <vector>

#include "engine/render/render_inputs.hpp"

namespace vistf {

/// Writes atomically; throws vistf::Error naming the path on failure.
void write_png(const std::filesystem::path& path, std::uint32_t width, std::uint32_t height, const std::vector<std::uint8_t>& rgba);
void write_png(const std::filesystem::path& path, const RgbaImage& image);

/// Tiles images (all the same size) into `columns` columns, left to right, top to bottom,
/// separated by a `gap`-pixel border of `border` colour. `labels` (one per image, or none)
/// are written into each tile's top-left corner (text.hpp).
RgbaImage contact_sheet(const std::vector<RgbaImage>& images, std::uint32_t columns, std::uint32_t gap = 4,
                        std::array<float, 4> border = {0.15f, 0.15f, 0.15f, 1.0f}, const std::vector<std::string>& labels = {});
/// The same with labels and the default gap and border.
RgbaImage labelled_sheet(const std::vector<RgbaImage>& images, std::uint32_t columns, const std::vector<std::string>& labels);

/// Reads an 8-bit PNG as RGBA (for golden images); throws InputError naming the path.
std::vector<std::uint8_t> read_png_rgba(const std::filesystem::path& path, std::uint32_t& width, std::uint32_t& height);

}  // namespace vistf
