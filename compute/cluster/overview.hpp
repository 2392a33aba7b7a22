#pragma once
// The automatic overview of the two-level clustering (Wang, Chapter 4) and the rendering of
// clusters and structures through the renderer's label hook.
//   colour: k colours picked far apart in CIELAB (distinct_colours), handed out in hue order
//     (red, yellow, green, blue, violet) along the classical MDS of the cluster centres to one
//     dimension: every cluster can be told from every other, and the hue still follows the
//     MDS order (a rainbow of MDS positions left most of a CT's clusters in one green);
//   opacity (eq. 4.11): o(i) = alpha N(int(i) gmag(i)) + beta, int and gmag the cluster's
//     mean intensity and gradient magnitude, N normalising over the clusters to [0, 1]; by
//     default then balanced by visibility (OverviewParams::Style::visibility), since eq. 4.11
//     gives the bright outer layer of a head the most opacity and it hides the rest.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "compute/cluster/cluster_assign.hpp"
#include "compute/cluster/cluster_visibility.hpp"
#include "engine/gpu/context.hpp"
#include "engine/render/render_inputs.hpp"

namespace vistf {

struct ClusterStyle {
    std::array<float, 3> rgb{1, 1, 1};
    float opacity = 0;  ///< per voxel length (the renderer corrects it for the step)
};

struct OverviewParams {
    /// eq411: the thesis's opacities (above); visibility: eq. 4.11's moved by Newton on D_JS
    /// until each cluster gets its share of the visibility (cluster_visibility.hpp).
    enum class Style { eq411, visibility } style = Style::visibility;
    double alpha = 0.5;   ///< [0, 0.5]
    double beta = 0.01;   ///< [0, 0.1]
    /// The visibility style's target and Newton; eq411 uses its views to measure the shares.
    ClusterVisibilityParams balance;
};
/// "eq411" or "visibility"; nullopt for another word.
std::optional<OverviewParams::Style> parse_overview_style(const std::string& name);
const char* name_of(OverviewParams::Style style);
void validate(const OverviewParams& p);

/// Classical (Torgerson) MDS of the centres to 1-D, scaled to [0, 1]; sign fixed so that the
/// cluster of lowest mean intensity sits nearest 0. All 0.5 for fewer than two clusters.
std::vector<double> mds_positions(const ClusterCentres& centres, const std::vector<double>& mean_intensity);
/// CIELAB (D65) of an sRGB colour with channels in [0, 1].
std::array<double, 3> cielab(const std::array<float, 3>& srgb);
/// `k` sRGB colours (k >= 0) chosen far apart in CIELAB by farthest-point selection over a
/// 16-level sRGB grid, restricted to L* in [40, 92] and chroma >= 20 (neither dark on the black
/// background nor grey); deterministic, sorted by hue from red through violet. For k = 35 every
/// two differ by a CIELAB distance above 25.
std::vector<std::array<float, 3>> distinct_colours(int k);
std::vector<ClusterStyle> overview_styles(const ClusterCentres& centres, const std::vector<double>& mean_intensity,
                                          const std::vector<double>& mean_gradient, const OverviewParams& params);

/// The label hook for `ids` (0 = background, cluster i at id i + 1) with `styles` per cluster;
/// a style of opacity 0 hides its cluster. Opacities are corrected for `step` voxels.
LabelHook cluster_label_hook(std::vector<std::uint16_t> ids, const std::vector<ClusterStyle>& styles, double step);

/// The view `camera` (default: as `vistf render` without a camera) of `vol` with its label hook
/// set, shown with settings.exposure (0: automatic).
RgbaImage render_clusters(const gpu::Context& ctx, const VolumeRenderData& vol, const RenderSettings& settings, const CameraSpec& camera = {});

}  // namespace vistf
