#include "compute/cluster/label_agreement.hpp"

#include <string>

#include "engine/util/errors.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <unordered_map>

namespace vistf {

LabelAgreement label_agreement(const std::vector<std::uint16_t>& clusters, const std::vector<std::int64_t>& labels) {
    if (clusters.size() != labels.size()) throw std::invalid_argument("label agreement: volumes differ in size");
    // The contingency table, keyed by (cluster, label).
    std::map<std::pair<std::uint16_t, std::int64_t>, double> n_ij;
    for (std::size_t i = 0; i < clusters.size(); ++i)
        if (clusters[i] > 0 && labels[i] > 0) n_ij[{clusters[i], labels[i]}] += 1;
    LabelAgreement a;
    std::unordered_map<std::uint16_t, double> row, row_max;
    std::unordered_map<std::int64_t, double> column;
    double n = 0;
    for (const auto& [key, count] : n_ij) {
        row[key.first] += count;
        row_max[key.first] = std::max(row_max[key.first], count);
        column[key.second] += count;
        n += count;
    }
    a.scored_voxels = static_cast<std::size_t>(n);
    if (n == 0) return a;
    double pure = 0;
    for (const auto& [c, m] : row_max) pure += m;
    a.purity = pure / n;
    auto pairs = [](double x) { return x * (x - 1) / 2; };
    double sum_ij = 0, sum_a = 0, sum_b = 0;
    for (const auto& [key, count] : n_ij) sum_ij += pairs(count);
    for (const auto& [c, count] : row) sum_a += pairs(count);
    for (const auto& [l, count] : column) sum_b += pairs(count);
    const double expected = n > 1 ? sum_a * sum_b / pairs(n) : 0, max_index = 0.5 * (sum_a + sum_b);
    a.adjusted_rand = max_index == expected ? 1.0 : (sum_ij - expected) / (max_index - expected);
    return a;
}

void check_label_grid(const Volume& volume, const std::string& volume_name, const Volume& labels, const std::string& labels_name) {
    if (labels.dims != volume.dims)
        throw InputError(labels_name + ": its grid " + std::to_string(labels.dims[0]) + "x" + std::to_string(labels.dims[1]) + "x" + std::to_string(labels.dims[2]) +
                         " differs from " + volume_name + "'s");
}

LabelAgreement label_agreement(const std::vector<std::uint16_t>& clusters, const Volume& labels, const std::string& labels_name) {
    if (labels.voxel_count() != clusters.size())
        throw InputError(labels_name + ": its grid " + std::to_string(labels.dims[0]) + "x" + std::to_string(labels.dims[1]) + "x" + std::to_string(labels.dims[2]) +
                         " differs from the clustered volume's");
    std::vector<std::int64_t> l(labels.voxel_count());
    for (std::size_t i = 0; i < l.size(); ++i) l[i] = static_cast<std::int64_t>(labels.value(i));
    const LabelAgreement a = label_agreement(clusters, l);
    if (a.scored_voxels == 0) throw InputError(labels_name + ": no labelled voxel lies outside the background; nothing to score");
    return a;
}

}  // namespace vistf
