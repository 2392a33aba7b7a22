#include "compute/rules/rule_outputs.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "compute/preprocess/background.hpp"
#include "compute/rules/rule_images.hpp"
#include "engine/render/image_io.hpp"
#include "engine/render/plot.hpp"

namespace vistf {

Volume target_volume(const Volume& input, const ApplyResult& result) {
    const auto& refined = result.refinement.refined;
    if (refined.size() != input.voxel_count())
        throw std::logic_error("target_volume: " + std::to_string(refined.size()) + " refined voxels for a grid of " + std::to_string(input.voxel_count()));
    Volume target;
    target.dims = input.dims;
    target.spacing = input.spacing;
    target.patient_axes = input.patient_axes;
    target.origin = input.origin;
    target.type = ScalarType::u8;
    target.data.resize(refined.size());
    std::memcpy(target.data.data(), refined.data(), refined.size());
    return target;
}

namespace {

RgbaImage labelled_slices_sheet(const Volume& volume, const SliceLabels& labels) {
    const std::vector<float> values = voxel_values(volume);
    const ValueRange range = value_range(volume);
    std::vector<RgbaImage> tiles;
    std::vector<std::string> names;
    for (const auto k : labels.slices) {
        tiles.push_back(slice_with_outline(values, volume.dims, labels.axis, k, static_cast<float>(range.min), static_cast<float>(range.max), labels.target,
                                           {1.0f, 0.2f, 0.1f}));
        names.push_back("slice " + std::to_string(k));
    }
    return labelled_sheet(tiles, static_cast<std::uint32_t>(tiles.size()), names);
}

RgbaImage fitness_plot(const GaResult& ga) {
    return line_plot({{ga.fitness_curve, {0.8f, 0.2f, 0.1f}, "best"}, {ga.mean_curve, {0.2f, 0.4f, 0.8f}, "population mean"}}, 520, 280, 0, 0,
                     {"GA fitness (eq. 5.2)", "generation", "fitness"});
}

RgbaImage refinement_sheet(const ApplyResult& result, const std::array<std::size_t, 3>& dims, int axis, std::size_t slice) {
    int max_count = 1;  // one scale for the four steps: the slice's largest n_fs
    for (const auto i : slice_voxels(dims, axis, {slice})) max_count = std::max<int>(max_count, result.counts[i]);
    const auto& r = result.refinement;
    return labelled_sheet({slice_counts(result.counts, dims, axis, slice, max_count), slice_counts(r.thresholded, dims, axis, slice, max_count),
                           slice_counts(r.selected2d, dims, axis, slice, max_count), slice_counts(r.refined, dims, axis, slice, max_count)},
                          4, {"n_fs", "thresholded", "2-D selection", "refined"});
}

}  // namespace

std::vector<std::pair<std::string, RgbaImage>> learn_pictures(const Volume& volume, const SliceLabels& labels, const LearnResult& result) {
    return {{"_slices.png", labelled_slices_sheet(volume, labels)}, {"_fitness.png", fitness_plot(result.ga)}};
}

std::vector<std::pair<std::string, RgbaImage>> apply_pictures(const Volume& volume, const ApplyResult& result, const SliceLabels* labels,
                                                              const RuleTemplate& rules) {
    const bool labelled = labels && !labels->slices.empty();
    const int axis = labelled ? labels->axis : rules.frequency.axis;
    const std::size_t slice = labelled ? labels->slices[labels->slices.size() / 2] : middle_slice_of(result.refinement.refined, volume.dims, axis);
    return {{"_refinement.png", refinement_sheet(result, volume.dims, axis, slice)}};
}

}  // namespace vistf
