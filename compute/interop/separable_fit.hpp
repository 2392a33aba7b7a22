#pragma once
// Fits of a 2-D TF's opacity table (intensity x gradient bins, intensity fastest) to the
// forms other tools render, each weighted by how many voxels fall in a bin:
// - separable (3D Slicer, VTK's 1-D mapper with gradient opacity): s(i) t(g), s, t >= 0,
//   max t = 1, by alternating weighted least squares;
// - 1-D (ParaView presets): the weighted mean over g;
// - niivue: s(i) (g_centre / g_max)^gamma, gamma on a grid, s by weighted least squares.
// Bins no voxel falls in get a small weight, so that their values still follow the table.
#include <array>
#include <cstdint>
#include <vector>

namespace vistf {

struct OpacityTable {
    std::uint32_t intensity_bins = 256, gradient_bins = 1;
    std::vector<double> alpha;    ///< per bin
    std::vector<double> weights;  ///< voxels per bin (occurrence)
    double at(std::uint32_t i, std::uint32_t g) const { return alpha[i + std::size_t{intensity_bins} * g]; }
};

struct SeparableOpacity {
    std::vector<double> scalar;    ///< per intensity bin, in [0, 1]
    std::vector<double> gradient;  ///< per gradient bin, in [0, 1], max 1
};
SeparableOpacity fit_separable(const OpacityTable& t, int iterations = 200);

/// Per intensity bin: the occurrence-weighted mean of the opacity over the gradient bins.
std::vector<double> fit_one_d(const OpacityTable& t);

struct PowerOpacity {
    double exponent = 0;        ///< gamma, 0 .. 4 in steps of 0.05
    std::vector<double> scalar;  ///< per intensity bin, in [0, 1]
};
/// t(g) = ((g + 0.5) / gradient_bins)^gamma.
PowerOpacity fit_gradient_power(const OpacityTable& t);
double power_factor(double exponent, double normalised_gradient);

/// Per intensity bin, the opacity-weighted mean colour over the gradient bins (the plain mean
/// where every bin of the row is transparent).
std::vector<std::array<double, 3>> opacity_weighted_colour(const std::vector<std::array<float, 4>>& rgba, std::uint32_t intensity_bins,
                                                           std::uint32_t gradient_bins);

}  // namespace vistf
