#pragma once
// Everything the ray caster reads, prepared on the host and shared by the GPU renderer and
// its C++ reference, so both see the very same bytes:
//   VolumeRenderData  per volume: texel levels, gradient volume, occupancy min/max blocks,
//                     optional label and opacity-multiplier volumes;
//   TfRenderData      per transfer function: the bin table, the intensity mapping, and which
//                     blocks can be visible under it (for empty-space skipping).
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "engine/render/camera.hpp"
#include "engine/render/render_params.hpp"
#include "engine/tf/transfer_function.hpp"
#include "engine/volume/texture_encoding.hpp"

namespace vistf {

struct RenderSettings {
    std::uint32_t width = 512, height = 512;
    double step = 0.5;               ///< sample distance in voxels (of the smallest spacing)
    bool shading = true;
    double shading_threshold = 0.02; ///< normalised gradient magnitude below which a sample is unshaded
    double ambient = 0.35, diffuse = 0.65, specular = 0.25, shininess = 24;
    bool jitter = true;
    std::uint32_t seed = 1;
    bool skipping = true;            ///< empty-space skipping (never changes the image)
    double early_termination = 0.99; ///< stop a ray once its opacity reaches this
    std::array<float, 4> background{0, 0, 0, 1};
    /// Display gain on the rendered colour (exposure.hpp): 0 = automatic, 1 = as rendered.
    /// Applied by the front ends' `expose` step, never by the ray caster.
    double exposure = 0;
};

/// Settings a user asked for: 1..16384 pixels a side, step [0.01, 16] voxels, exposure 0
/// (automatic) or [1e-6, 64]; throws InvalidParameter naming the parameter.
void validate(const RenderSettings& settings);

/// Label hook (two-level clustering): a u16 id per voxel (nearest voxel), an RGBA per id.
/// An id whose alpha is 0 is hidden (the visibility mask).
struct LabelHook {
    std::vector<std::uint16_t> ids;                 ///< one per voxel
    std::vector<std::array<float, 4>> rgba;         ///< per id
    bool replace = true;                            ///< replace the TF (true) or modulate it
    /// Each sample's label by the membership of its 8 neighbouring voxels (smooth boundaries,
    /// shaders/common/raycast_common.glsl's smooth_label); false: the nearest voxel's, whose
    /// cube faces show as a weave on the voxel grid.
    bool smooth = true;
};

struct VolumeRenderData {
    std::array<std::uint32_t, 3> dims{};
    Vec3 spacing{1, 1, 1};
    Vec3 extent{0, 0, 0};  ///< mm
    TextureEncoding encoding;
    ValueRange range;
    std::vector<std::byte> levels;       ///< u8 or u16 texels (encoding.texel)
    std::vector<std::uint8_t> gradient;  ///< RGBA8 per voxel: -g/|g| * 0.5 + 0.5, min(1, |g| / gradient_max)
    double gradient_max = 1;             ///< data units per mm that maps to 1
    static constexpr std::uint32_t block = 8;
    std::array<std::uint32_t, 3> blocks{};
    std::vector<std::uint16_t> block_min, block_max;  ///< level range over each block's footprint
    std::vector<std::uint8_t> block_gradient_max;     ///< over the same footprint
    std::optional<LabelHook> labels;
    std::optional<std::vector<float>> opacity_multiplier;  ///< per voxel (nearest), rule-enhanced TF
    /// 1 per voxel without data (no_data.hpp), empty when there is none: samples whose nearest
    /// voxel has no data are transparent and fall in no visibility bin.
    std::vector<std::uint8_t> no_data;
    std::size_t no_data_voxels = 0;

    double min_spacing() const { return std::min({spacing[0], spacing[1], spacing[2]}); }
};

/// Robust gradient maximum: the 99.9th percentile of the gradient magnitude (data/mm).
double robust_gradient_max(const Volume& v);

/// Builds texels, gradients (central differences on the physical grid, one-sided at the
/// border and next to voxels without data), the no-data mask and the block grid.
/// `gradient_max` nullopt: robust_gradient_max (of the voxels with data).
VolumeRenderData prepare_volume(const Volume& v, std::optional<double> gradient_max = std::nullopt);

struct TfRenderData {
    std::uint32_t intensity_bins = 256, gradient_bins = 1;
    /// RGBA per bin, intensity fastest, with opacity already corrected for the sampling
    /// step: alpha' = 1 - (1 - alpha)^(step / reference length). Per bin, not per sample.
    std::vector<float> table;
    double step = 0.5;  ///< the step (voxels) the table is corrected for
    float map_scale = 1, map_offset = 0;  ///< normalised intensity = scale * texel + offset
    std::array<double, 2> intensity_domain{0, 1};
    std::vector<std::uint8_t> occupancy;  ///< per block: 1 if any sample in it can be visible
};

/// `tf`'s intensity domain "auto" resolves to the volume's range; opacities are corrected
/// for a sampling step of `step` voxels (RenderSettings::step).
TfRenderData prepare_tf(const TransferFunction& tf, const VolumeRenderData& vol, double step);
/// `tf` with an "auto" intensity domain pinned to the volume's value range and the gradient
/// maximum to the volume's (which the renderer normalises by), so that a saved TF means the
/// same when it is loaded again.
TransferFunction pin_domains(TransferFunction tf, const VolumeRenderData& vol);

/// The per-voxel hooks a render uses, apart from the volume they apply to: a viewer keeps its
/// prepared volume immutable (shared with jobs on other threads) and changes these alone.
/// Pointers, read only while a renderer is built or its parameters are made; null: none.
struct RenderHooks {
    const LabelHook* labels = nullptr;
    const std::vector<float>* opacity_multiplier = nullptr;  ///< per voxel (nearest)
};
/// The hooks `vol` carries itself.
RenderHooks hooks_of(const VolumeRenderData& vol);

/// The parameter block for one image. Throws std::invalid_argument if `tf` was prepared for
/// another step than `s.step`.
RenderParams make_render_params(const Camera& cam, const RenderSettings& s, const VolumeRenderData& vol, const TfRenderData& tf);
/// The same with `hooks` in place of those `vol` carries.
RenderParams make_render_params(const Camera& cam, const RenderSettings& s, const VolumeRenderData& vol, const TfRenderData& tf, const RenderHooks& hooks);

/// A rendered image: linear RGBA floats, row 0 at the top.
struct RgbaImage {
    std::uint32_t width = 0, height = 0;
    std::vector<float> rgba;
    std::vector<std::uint8_t> to_rgba8() const;
};

}  // namespace vistf
