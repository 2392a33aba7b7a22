#pragma once
// An RGBA8 picture on the host, row 0 at the top: what the viewer blits into its window.
#include <cstdint>
#include <vector>

namespace vistf::viewer {

struct Pixels {
    std::uint32_t width = 0, height = 0;
    std::vector<std::uint8_t> rgba;
};

}  // namespace vistf::viewer
