#pragma once
// The visibility-driven 2-D TF (Wang, Chapter 3) as one call for every front end: the IGM
// histograms, the target visibility, Newton's method on D_JS over GPU visibility, the colours
// by normalized cut in CIELAB, and the TF assembled from them. The command line, the viewer,
// the tests and the benchmarks call these; none re-assembles the pipeline.
//
//   histogram  -> 256 x 16 occurrence (opacity bins) and 256 x 256 log IGM histogram (colours)
//   target     -> q(b) from the strategy, threshold and prior (target.hpp)
//   newton     -> opacities minimising D_JS(p, q), p observed by ray casting (optimize.hpp)
//   level      -> the global opacity level, as opaque as D_JS allows (opacity_level.hpp)
//   colour     -> normalized cut of the 256 x 256 histogram, segments into CIELAB (color_tf.hpp)
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "compute/autotf/color_tf.hpp"
#include "compute/autotf/opacity_level.hpp"
#include "compute/autotf/optimize.hpp"
#include "compute/autotf/target.hpp"
#include "compute/histogram/igm_histogram.hpp"
#include "compute/visibility/visibility.hpp"
#include "engine/render/device_volume.hpp"
#include "engine/render/view_frame.hpp"
#include "engine/render/render_inputs.hpp"
#include "engine/tf/transfer_function.hpp"
#include "engine/util/progress.hpp"

namespace vistf {

/// The thesis's grid: opacities per 256 intensity x 16 gradient-magnitude bins, colours from
/// the 256 x 256 histogram.
inline constexpr std::uint32_t kAutoTfIntensityBins = 256, kAutoTfGradientBins = 16, kColorHistogramGradientBins = 256;

struct AutoTfParams {
    /// int, gmag, occ-int, occ-gmag (optimised); prop-int, prop-gmag (baselines: opacity
    /// proportional to intensity or gradient magnitude, no optimisation).
    std::string target = "int";
    TargetParams target_params;  ///< its strategy is taken from `target`
    VisibilityParams visibility;
    NewtonParams newton;
    /// After Newton: kAutoOpacityScale, or a fixed optical-depth factor in [1, 64] (1: the TF
    /// exactly as Newton left it, the thesis's form).
    double opacity_scale = kAutoOpacityScale;
    ColorTfParams color;
    /// The volume's file, if it came from one: the TF's provenance names it ("input"), made
    /// absolute, so that `tf export` and the viewer find it from any folder.
    std::string source;
};

/// The target an auto-TF was designed for, read back from the provenance run_auto_tf writes
/// (target, threshold, prior, views); nullopt for any other TF and for the baselines.
struct AutoTfTargetOf {
    std::string target;
    TargetParams params;
    int views = 6;
};
std::optional<AutoTfTargetOf> auto_tf_target_of(const nlohmann::json& provenance);

/// True for prop-int and prop-gmag.
bool is_baseline_target(const std::string& target);
/// Throws InvalidParameter naming the first parameter out of range.
void validate(const AutoTfParams& params);

struct AutoTfHistograms {
    IgmHistogram occurrence;  ///< kAutoTfIntensityBins x kAutoTfGradientBins
    IgmHistogram colour;      ///< kAutoTfIntensityBins x kColorHistogramGradientBins
};
AutoTfHistograms auto_tf_histograms(const DeviceVolume& volume);

struct AutoTfResult {
    TransferFunction tf;                ///< colours and opacities, with provenance
    std::vector<float> opacity;         ///< per bin, uncorrected
    std::vector<double> q;              ///< target visibility; empty for the baselines
    std::optional<NewtonResult> newton; ///< empty for the baselines
    /// The level chosen after Newton; `opacity` and the TF are its. Empty for the baselines.
    std::optional<OpacityLevel> level;
    ColorTf colors;
    AutoTfHistograms histograms;
    std::uint64_t visibility_runs = 0;  ///< runs recorded for replay (0: marched every time)
    /// Where the evaluations after the first ran: "host" (the runs replayed on the host's
    /// threads), "device" (replayed by the shader), "cuda" (by the CUDA kernel,
    /// params.visibility.backend) or "march" (no runs kept).
    std::string visibility_replay;
    Backend backend = Backend::vulkan;  ///< what ran the visibility's kernels (cuda: the replays)
    std::uint32_t rays_per_view = 0;    ///< rays per view side the visibility was cast with
    struct Timings {
        double histogram = 0, visibility_setup = 0, optimization = 0, color = 0, ncut = 0;
    } timings_s;
    /// D_JS per Newton evaluation (empty for the baselines).
    const std::vector<double>& js_divergence() const;
    /// D_JS of the TF written and shown (after the level), 0 for the baselines.
    double js_divergence_shown() const { return level ? level->js_divergence : 0.0; }
};

/// Reports the stages "histogram", "visibility", "newton" (per evaluation), "opacity level"
/// (optimised targets only) and "colour";
/// cancellation is checked between them and between Newton evaluations.
/// `volume` is uploaded once (DeviceVolume) and shared by the histograms and the visibility.
AutoTfResult run_auto_tf(const DeviceVolume& volume, const AutoTfParams& params, const Progress& progress = Progress::none());

/// Fig. 3.4's six variants, in order: the four optimised targets, then the two baselines.
inline const char* const kAutoTfComparisonTargets[] = {"int", "gmag", "occ-int", "occ-gmag", "prop-int", "prop-gmag"};

struct AutoTfVariant {
    std::string target;
    TransferFunction tf;
    std::vector<double> js_divergence;       ///< per Newton evaluation; empty for the baselines
    double opacity_scale = 1;                ///< the level chosen after Newton
    double js_divergence_to_int_target = 0;  ///< of what it shows, so that baselines compare too
    RgbaImage image;
};

struct AutoTfComparison {
    std::vector<AutoTfVariant> variants;
    ColorTf colors;  ///< shared by every variant
    std::uint64_t visibility_runs = 0;
    Backend backend = Backend::vulkan;  ///< what ran the visibility's kernels
    RgbaImage sheet;  ///< 3 columns, the variants in order, shown with one exposure gain
    double exposure_gain = 1;
    struct Timings {
        double histogram = 0, visibility_setup = 0, color = 0, optimization_and_render = 0;
    } timings_s;
};

/// `params.target` is ignored; each variant is rendered from the default camera at
/// `tile_size` pixels; `exposure` as RenderSettings::exposure (0: automatic over all tiles). Reports "histogram", "colour", "visibility", then one stage per variant.
/// `frame`: how the volume faces the default camera (view_frame.hpp).
AutoTfComparison run_auto_tf_comparison(const DeviceVolume& volume, const AutoTfParams& params, std::uint32_t tile_size = 384,
                                        const Progress& progress = Progress::none(), double exposure = 0, const ViewFrame& frame = {});

/// What `--render` shows: the default view at `settings` and a 3-column sheet of the six axis
/// views at `sheet_tile` pixels each, with the same sample step (so the same TF table).
/// Both are shown with one exposure gain (settings.exposure, or automatic from the view).
struct TfRenderings {
    RgbaImage view, sheet;
    double exposure_gain = 1;
};
/// The views are named in `frame` (view_frame.hpp), as `vistf render` names them.
TfRenderings render_default_and_axis_views(const DeviceVolume& volume, const TransferFunction& tf, const RenderSettings& settings,
                                           std::uint32_t sheet_tile = 256, const ViewFrame& frame = {});

}  // namespace vistf
