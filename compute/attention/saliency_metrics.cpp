#include "compute/attention/saliency_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "engine/util/errors.hpp"

namespace vistf::attention {

namespace {

Map on_grid(const Map& s, const Map& like) { return s.same_size(like) ? s : resized_bilinear(s, like.width, like.height); }

std::vector<double> values_at_fixations(const Map& s, const Map& fixated) {
    std::vector<double> out;
    for (std::size_t i = 0; i < s.size(); ++i)
        if (fixated.v[i] > 0) out.push_back(s.v[i]);
    if (out.empty()) throw InputError("saliency metrics: the fixation map has no fixated pixel");
    return out;
}

/// Trapezoidal area under (fp, tp), both starting at 0 and ending at 1.
double trapezoid(const std::vector<double>& fp, const std::vector<double>& tp) {
    double area = 0;
    for (std::size_t i = 1; i < fp.size(); ++i) area += (fp[i] - fp[i - 1]) * (tp[i] + tp[i - 1]) / 2;
    return area;
}

/// One Borji-style ROC: thresholds k*step for k = floor(max/step)..0, as MATLAB's
/// fliplr(0:step:max).
double threshold_grid_auc(const std::vector<double>& positives, std::vector<double> negatives, double step) {
    double hi = 0;
    for (double v : positives) hi = std::max(hi, v);
    for (double v : negatives) hi = std::max(hi, v);
    const int steps = static_cast<int>(std::floor(hi / step + 1e-10));
    std::vector<double> pos = positives;
    std::sort(pos.begin(), pos.end());
    std::sort(negatives.begin(), negatives.end());
    auto at_least = [](const std::vector<double>& sorted, double t) {
        return static_cast<double>(sorted.end() - std::lower_bound(sorted.begin(), sorted.end(), t));
    };
    std::vector<double> tp{0}, fp{0};
    for (int k = steps; k >= 0; --k) {
        const double t = k * step;
        tp.push_back(at_least(pos, t) / static_cast<double>(pos.size()));
        fp.push_back(at_least(negatives, t) / static_cast<double>(negatives.size()));
    }
    tp.push_back(1);
    fp.push_back(1);
    return trapezoid(fp, tp);
}

Map unit_sum(Map m) {
    const double s = sum(m);
    if (s != 0)
        for (double& x : m.v) x /= s;
    return m;
}

bool any_nonzero(const Map& m) {
    return std::any_of(m.v.begin(), m.v.end(), [](double x) { return x != 0; });
}

void check_same_grid(const Map& a, const Map& b, const char* what) {
    if (!a.same_size(b))
        throw InputError(std::string(what) + ": maps differ in size (" + std::to_string(a.width) + " x " + std::to_string(a.height) + " vs " + std::to_string(b.width) + " x " +
                         std::to_string(b.height) + ")");
}

}  // namespace

double auc_judd(const Map& saliency, const Map& fixated, bool jitter, std::uint64_t seed) {
    Map s = on_grid(saliency, fixated);
    if (jitter) {
        std::mt19937_64 rng(seed);
        std::uniform_real_distribution<double> u(0.0, 1.0);
        for (double& x : s.v) x += u(rng) / 1e7;
    }
    s = min_max_normalized(s);
    std::vector<double> th = values_at_fixations(s, fixated);
    std::sort(th.begin(), th.end(), std::greater<>());
    std::vector<double> all = s.v;
    std::sort(all.begin(), all.end(), std::greater<>());
    const double n = static_cast<double>(th.size()), N = static_cast<double>(all.size());
    std::vector<double> tp{0}, fp{0};
    std::size_t above = 0;  // #{pixels with S >= t}, t falling
    for (std::size_t i = 0; i < th.size(); ++i) {
        while (above < all.size() && all[above] >= th[i]) ++above;
        tp.push_back(static_cast<double>(i + 1) / n);
        fp.push_back((static_cast<double>(above) - static_cast<double>(i + 1)) / (N - n));
    }
    tp.push_back(1);
    fp.push_back(1);
    return trapezoid(fp, tp);
}

double auc_borji(const Map& saliency, const Map& fixated, int splits, double step, std::uint64_t seed) {
    if (splits < 1) throw InvalidParameter("splits", splits, "1 or more");
    if (!(step > 0)) throw InvalidParameter("auc-step", step, "(0, 1]");
    const Map s = min_max_normalized(on_grid(saliency, fixated));
    const std::vector<double> pos = values_at_fixations(s, fixated);
    std::mt19937_64 rng(seed);
    std::uniform_int_distribution<std::size_t> pick(0, s.size() - 1);
    double total = 0;
    for (int k = 0; k < splits; ++k) {
        std::vector<double> neg(pos.size());
        for (double& v : neg) v = s.v[pick(rng)];
        total += threshold_grid_auc(pos, std::move(neg), step);
    }
    return total / splits;
}

double auc_shuffled(const Map& saliency, const Map& fixated, const Map& other, int splits, double step, std::uint64_t seed) {
    if (splits < 1) throw InvalidParameter("splits", splits, "1 or more");
    if (!(step > 0)) throw InvalidParameter("auc-step", step, "(0, 1]");
    check_same_grid(fixated, other, "shuffled AUC");
    const Map s = min_max_normalized(on_grid(saliency, fixated));
    const std::vector<double> pos = values_at_fixations(s, fixated);
    std::vector<std::size_t> candidates;
    for (std::size_t i = 0; i < other.size(); ++i)
        if (other.v[i] > 0) candidates.push_back(i);
    if (candidates.empty()) throw InputError("shuffled AUC: no fixations of other images to draw negatives from");
    const std::size_t m = std::min(pos.size(), candidates.size());
    std::mt19937_64 rng(seed);
    double total = 0;
    for (int k = 0; k < splits; ++k) {
        std::shuffle(candidates.begin(), candidates.end(), rng);
        std::vector<double> neg(m);
        for (std::size_t i = 0; i < m; ++i) neg[i] = s.v[candidates[i]];
        total += threshold_grid_auc(pos, std::move(neg), step);
    }
    return total / splits;
}

double nss(const Map& saliency, const Map& fixated) {
    const Map s = on_grid(saliency, fixated);
    const double mu = mean(s), sd = sample_std(s);
    const auto at = values_at_fixations(s, fixated);
    double acc = 0;
    for (double v : at) acc += sd > 0 ? (v - mu) / sd : 0.0;
    return acc / static_cast<double>(at.size());
}

double cc(const Map& saliency, const Map& fixation_map) {
    const Map a = on_grid(saliency, fixation_map);
    const double ma = mean(a), mb = mean(fixation_map);
    double sab = 0, saa = 0, sbb = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const double da = a.v[i] - ma, db = fixation_map.v[i] - mb;
        sab += da * db;
        saa += da * da;
        sbb += db * db;
    }
    return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : 0.0;
}

double sim(const Map& saliency, const Map& fixation_map) {
    Map a = on_grid(saliency, fixation_map), b = fixation_map;
    if (any_nonzero(a)) a = unit_sum(min_max_normalized(a));
    if (any_nonzero(b)) b = unit_sum(min_max_normalized(b));
    double acc = 0;
    for (std::size_t i = 0; i < a.size(); ++i) acc += std::min(a.v[i], b.v[i]);
    return acc;
}

double kl_divergence(const Map& saliency, const Map& fixation_map) {
    const Map p = unit_sum(on_grid(saliency, fixation_map)), q = unit_sum(fixation_map);
    double acc = 0;
    for (std::size_t i = 0; i < p.size(); ++i) acc += q.v[i] * std::log(kMatlabEps + q.v[i] / (p.v[i] + kMatlabEps));
    return acc;
}

double information_gain(const Map& saliency, const Map& fixated, const Map& baseline) {
    const Map s = unit_sum(min_max_normalized(on_grid(saliency, fixated)));
    const Map b = unit_sum(min_max_normalized(on_grid(baseline, fixated)));
    double acc = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < s.size(); ++i)
        if (fixated.v[i] > 0) {
            acc += std::log2(kMatlabEps + s.v[i]) - std::log2(kMatlabEps + b.v[i]);
            ++n;
        }
    if (n == 0) throw InputError("saliency metrics: the fixation map has no fixated pixel");
    return acc / static_cast<double>(n);
}

}  // namespace vistf::attention
