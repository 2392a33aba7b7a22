#pragma once
// How well a clustering agrees with a reference labelling, over the voxels where both say
// something (cluster id > 0: not background; label > 0: labelled):
//   purity  sum over clusters of its most frequent label's count, over the voxels scored;
//   adjusted Rand index (Hubert & Arabie 1985).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/volume/volume.hpp"

namespace vistf {

struct LabelAgreement {
    double purity = 0, adjusted_rand = 0;
    std::size_t scored_voxels = 0;
};

/// `clusters` and `labels` per voxel, of one length; throws std::invalid_argument otherwise.
LabelAgreement label_agreement(const std::vector<std::uint16_t>& clusters, const std::vector<std::int64_t>& labels);

/// The same against a label volume on the clusters' grid (its values as integer labels);
/// throws InputError naming `labels_name` when its grid differs or no labelled voxel lies
/// outside the background (nothing to score).
LabelAgreement label_agreement(const std::vector<std::uint16_t>& clusters, const Volume& labels, const std::string& labels_name);

/// Before the clustering's minutes: throws InputError naming `labels_name` when `labels` lies
/// on another grid than `volume` (named `volume_name`).
void check_label_grid(const Volume& volume, const std::string& volume_name, const Volume& labels, const std::string& labels_name);

}  // namespace vistf
