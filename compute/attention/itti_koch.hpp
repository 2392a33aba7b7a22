#pragma once
// The saliency model of Itti, Koch & Niebur (IEEE PAMI 20(11), 1998), as the thesis uses it
// to predict where people look at a rendering:
//   1. Dyadic Gaussian pyramids (5-tap binomial filter, subsampling by 2, levels 0..8) of
//      intensity I = (r + g + b) / 3, of the colour opponencies RG = (r - g) / max(r, g, b)
//      and BY = (b - min(r, g)) / max(r, g, b) (Walther & Koch 2006; 0 where max < 0.1), and
//      of Gabor orientation energy (quadrature pair) at 0, 45, 90 and 135 degrees of the I
//      pyramid.
//   2. Centre-surround differences |F(c) - F(s)|, the surround interpolated bilinearly to
//      the centre level, with a linear ramp to zero over the outer `border_fraction` of each
//      side (near the border the surround is made of repeated edge pixels).
//   3. The normalisation operator N(.): scale a map to [0, 1], find its local maxima
//      (3 x 3 neighbourhood, at least 10% of the maximum), and multiply the map by
//      (1 - m)^2 with m the mean of the local maxima other than the global one: maps with one
//      strong peak are promoted, maps with many comparable peaks suppressed.
//   4. Conspicuity maps at pyramid level `map_level`: I' = sum N(I(c,s)), C' = sum N(RG) +
//      N(BY), O' = sum over angles of N(sum N(O(c,s,angle))); S = the weighted mean of N(I'),
//      N(C') and N(O').
//   5. S is optionally blurred (Gaussian, `blur_fraction` x the larger side), interpolated
//      bilinearly to the image size and min-max normalised to [0, 1].
// Defaults: the paper uses centres {2, 3, 4}, surround deltas {3, 4} and level 4. Ours follow
// the scales of the GBVS package's ittikochmap (maps at 1/8 of the image, centres {2, 3}),
// with surround deltas {1, 2}; on OSIE image 1001 they correlate with its map at CC 0.72 and
// predict the fixations better (AUC-Judd 0.70 vs 0.64, NSS 0.64 vs 0.36). The paper's
// scales give AUC-Judd 0.77 there but a blurrier map (CC 0.42). The orientation channel uses
// quadrature energy rather than the real Gabor response.
#include <vector>

#include "compute/attention/image_files.hpp"
#include "compute/attention/map.hpp"

namespace vistf::attention {

struct IttiKochParams {
    int map_level = 3;                          ///< pyramid level of the conspicuity maps (3: 1/8 size)
    std::vector<int> centre_levels = {2, 3};
    std::vector<int> surround_deltas = {1, 2};  ///< surround level = centre + delta (<= 8)
    double border_fraction = 0.1;               ///< border attenuation, fraction of the larger side
    double blur_fraction = 0.0;                 ///< final blur sigma, fraction of the larger side
    double gabor_wavelength = 4.0; ///< pixels at each pyramid level
    double gabor_sigma = 2.0;      ///< envelope standard deviation, pixels
    double weight_intensity = 1, weight_color = 1, weight_orientation = 1;
};

struct IttiKochMaps {
    Map saliency;                                ///< image size, [0, 1]
    Map intensity, color, orientation;           ///< conspicuity maps at map_level, N(.) applied
};

/// Throws InvalidParameter or OptionError naming the parameter (map-level, border, blur, weights).
IttiKochMaps itti_koch(const RgbImage& image, const IttiKochParams& params = {});

/// The saliency models there are: "itti"; throws OptionError naming {model}.
void require_saliency_model(const std::string& model);

/// The N(.) operator of step 3 (exposed for tests).
Map itti_normalize(const Map& map);

}  // namespace vistf::attention
