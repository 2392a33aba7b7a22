#pragma once
// The IGM histogram: voxel counts over intensity x gradient magnitude, the space of the 2-D
// transfer functions. Intensity is quantised over the volume's range, gradient magnitude
// over [0, gradient_max] (the robust maximum unless given), clamped into the top bin.
// Binned exactly as the renderer and the visibility pass bin a sample at a voxel centre.
// Voxels without data (no_data.hpp) are not counted.
// GPU kernel: shaders/igm_histogram.comp; igm_histogram_reference is its C++ twin.
#include <optional>
#include <vector>

#include "engine/gpu/context.hpp"
#include "engine/io/map_io.hpp"
#include "engine/render/device_volume.hpp"
#include "engine/render/render_inputs.hpp"
#include "engine/volume/volume.hpp"

namespace vistf {

struct IgmHistogram {
    int intensity_bins = 256, gradient_bins = 256;
    std::vector<double> counts;  ///< intensity fastest: counts[i + intensity_bins * g]
    ValueRange intensity_range;
    double gradient_max = 1;
};

/// The host reference on the renderer's inputs (texel levels and gradient volume).
IgmHistogram igm_histogram_reference(const VolumeRenderData& vol, int intensity_bins, int gradient_bins);
/// The same on the GPU (one dispatch, integer atomics).
IgmHistogram igm_histogram_gpu(const DeviceVolume& volume, int intensity_bins, int gradient_bins);
/// Uploads `vol` for this one histogram.
IgmHistogram igm_histogram_gpu(const gpu::Context& ctx, const VolumeRenderData& vol, int intensity_bins, int gradient_bins);
/// Convenience: prepares the volume (gradients, robust maximum) and runs the reference.
IgmHistogram igm_histogram(const Volume& v, int intensity_bins, int gradient_bins, std::optional<double> gradient_max = std::nullopt);

/// log(1 + count) as a map with gradient along rows (row g) and intensity along columns.
io::Map2D log_map(const IgmHistogram& h);

}  // namespace vistf
