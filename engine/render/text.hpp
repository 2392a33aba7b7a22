#pragma once
// Labels on pictures (contact-sheet tiles: view names, variants and their D_JS): text
// rasterised by stb_truetype (Debian's libstb) from DejaVu Sans (Debian's fonts-dejavu-core,
// which the set-up installs), or from the TrueType file VISTF_FONT names. Without a readable
// font the labels are left out, and has_font() says so; a picture is never refused for it.
#include <array>
#include <string_view>

#include "engine/render/render_inputs.hpp"

namespace vistf {

/// True when a font was found (loaded once, on first use).
bool has_font();
/// Width in pixels of `text` (UTF-8) at `pixels` high; 0 without a font.
int text_width(std::string_view text, float pixels);
/// Draws `text` (UTF-8) with its line's top-left corner at (x, y), `pixels` high, in `rgb`;
/// clipped to the image.
void draw_text(RgbaImage& image, int x, int y, std::string_view text, float pixels, std::array<float, 3> rgb);
/// The same over a translucent dark box (its corner at x, y), so that it reads on any picture.
void draw_label(RgbaImage& image, int x, int y, std::string_view text, float pixels, std::array<float, 3> rgb = {1, 1, 1});

}  // namespace vistf
