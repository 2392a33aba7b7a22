#pragma once
// Colour TF (Wang, section 3.2.2): normalized cut of the log IGM histogram into segments;
// each segment's centroid (weighted by log occurrence, eq. 3.22) is mapped by the
// homography that takes the centroids' bounding box onto the corners of the CIELAB (a, b)
// plane at L = 60 (normalised DLT), and coloured there, moved into the sRGB gamut.
#include <array>
#include <vector>

#include "compute/ncut/ncut.hpp"

namespace vistf {

using Mat3 = std::array<std::array<double, 3>, 3>;

/// Homography taking src[i] to dst[i] (4 pairs), by the normalised direct linear transform
/// (Hartley & Zisserman, alg. 4.2).
Mat3 homography_dlt(const std::array<std::array<double, 2>, 4>& src, const std::array<std::array<double, 2>, 4>& dst);
std::array<double, 2> apply_homography(const Mat3& h, std::array<double, 2> p);

/// CIELAB (D65) <-> sRGB in [0, 1] (IEC 61966-2-1 transfer curve). `in_gamut` tells
/// whether the colour needed no clamping.
std::array<double, 3> lab_to_srgb(std::array<double, 3> lab, bool* in_gamut = nullptr);
std::array<double, 3> srgb_to_lab(std::array<double, 3> rgb);
/// The most saturated colour of the same L and hue inside the sRGB gamut.
std::array<double, 3> lab_to_srgb_in_gamut(std::array<double, 3> lab);

struct ColorTfParams {
    int segments = 10;
    double lightness = 60;
    double ab_extent = 100;  ///< the (a, b) plane's corners at +-ab_extent
    NcutParams ncut;         ///< k is taken from `segments`
};

struct ColorTf {
    NcutResult segmentation;                       ///< of the log histogram (empty bins left out)
    std::vector<std::array<double, 2>> centroids;  ///< per segment, (intensity, gradient) in bins
    std::vector<std::array<double, 3>> lab, rgb;   ///< per segment
    /// RGB per opacity bin (intensity_bins x gradient_bins of the opacity TF).
    std::vector<std::array<float, 3>> bin_rgb;
};

/// `counts`: the 256 x 256 IGM histogram (intensity fastest). `opacity_bins`: the opacity
/// TF's resolution, e.g. {256, 16}; each bin takes the majority segment of its cells.
ColorTf color_transfer_function(const std::vector<double>& counts, int width, int height, std::array<int, 2> opacity_bins,
                                const ColorTfParams& params);

}  // namespace vistf
