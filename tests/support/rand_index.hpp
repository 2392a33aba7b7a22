#pragma once
// Adjusted Rand index (Hubert & Arabie) of two labelings; entries < 0 in `truth` are ignored.
#include <cmath>
#include <map>
#include <vector>

namespace vistf::test {

inline double adjusted_rand_index(const std::vector<int>& truth, const std::vector<int>& pred) {
    std::map<std::pair<int, int>, double> n_ij;
    std::map<int, double> a, b;
    double n = 0;
    for (std::size_t i = 0; i < truth.size(); ++i) {
        if (truth[i] < 0) continue;
        n_ij[{truth[i], pred[i]}] += 1;
        a[truth[i]] += 1;
        b[pred[i]] += 1;
        n += 1;
    }
    auto c2 = [](double x) { return x * (x - 1) / 2; };
    double sum_ij = 0, sum_a = 0, sum_b = 0;
    for (const auto& [k, v] : n_ij) sum_ij += c2(v);
    for (const auto& [k, v] : a) sum_a += c2(v);
    for (const auto& [k, v] : b) sum_b += c2(v);
    const double expected = sum_a * sum_b / c2(n), max_index = 0.5 * (sum_a + sum_b);
    return max_index == expected ? 1.0 : (sum_ij - expected) / (max_index - expected);
}

}  // namespace vistf::test
