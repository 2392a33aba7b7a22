#include "compute/attention/fixation_map.hpp"

#include <cmath>
#include <numbers>

#include <Eigen/Dense>

#include "engine/util/errors.hpp"

namespace vistf::attention {

namespace {

/// k(d) = (1/n) sum_{f=-n/2}^{n/2-1} G(f) e^{2 pi i f d / n} for d = 0..n-1. The imaginary
/// parts cancel pairwise; the unpaired f = -n/2 term has sin(pi d) = 0 at integer d.
std::vector<double> circular_kernel(int n, double cutoff) {
    const double s = cutoff / std::sqrt(std::numbers::ln2);
    std::vector<double> cosine(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) cosine[static_cast<std::size_t>(i)] = std::cos(2 * std::numbers::pi * i / n);
    std::vector<double> g;  // G(f) for f = 0.., cut where it underflows
    for (int f = 0; f <= n / 2; ++f) {
        const double v = std::exp(-static_cast<double>(f) * f / (s * s));
        if (v == 0) break;
        g.push_back(v);
    }
    std::vector<double> k(static_cast<std::size_t>(n));
    for (int d = 0; d < n; ++d) {
        double acc = g[0];
        for (std::size_t f = 1; f < g.size(); ++f) {
            const double c = cosine[(f * static_cast<std::size_t>(d)) % static_cast<std::size_t>(n)];
            acc += (static_cast<int>(f) == n / 2 ? 1.0 : 2.0) * g[f] * c;  // +f and -f, except -n/2 alone
        }
        k[static_cast<std::size_t>(d)] = acc / n;
    }
    return k;
}

int padded_size(int w, int h) {
    int n = std::max(w, h);
    n += n % 2;
    int p = 1;
    while (p < n) p *= 2;
    return p;
}

}  // namespace

Map binary_fixation_map(const SelectedFixations& sel) {
    Map m(sel.width, sel.height);
    for (const auto& p : sel.points) m.at(p.x, p.y) = 1.0;
    return m;
}

Map participant_count_map(const SelectedFixations& sel) {
    // One binary map per participant, summed: a pixel counts a participant once.
    std::vector<std::vector<bool>> seen(sel.participants.size(), std::vector<bool>(static_cast<std::size_t>(sel.width) * static_cast<std::size_t>(sel.height)));
    Map m(sel.width, sel.height);
    for (const auto& p : sel.points) {
        const std::size_t i = static_cast<std::size_t>(p.y) * static_cast<std::size_t>(sel.width) + static_cast<std::size_t>(p.x);
        auto&& bit = seen[static_cast<std::size_t>(p.participant)][i];
        if (!bit) {
            bit = true;
            m.v[i] += 1.0;
        }
    }
    return m;
}

Map duration_map(const SelectedFixations& sel) {
    Map m(sel.width, sel.height);
    for (const auto& p : sel.points) m.at(p.x, p.y) += p.duration_ms;
    return m;
}

Map mit_gaussian_blur(const Map& in, double cutoff) {
    if (!(cutoff > 0) || !std::isfinite(cutoff)) throw InvalidParameter("cutoff", cutoff, "(0, inf) cycles per image");
    const int w = in.width, h = in.height, n = padded_size(w, h);
    const auto k = circular_kernel(n, cutoff);
    auto kd = [&](int d) { return k[static_cast<std::size_t>(((d % n) + n) % n)]; };
    // Rows of the input that hold anything, each convolved along x: T (r x w).
    std::vector<int> rows;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            if (in.at(x, y) != 0) {
                rows.push_back(y);
                break;
            }
    Eigen::MatrixXd T = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(rows.size()), w);
    for (std::size_t r = 0; r < rows.size(); ++r)
        for (int x0 = 0; x0 < w; ++x0) {
            const double v = in.at(x0, rows[r]);
            if (v == 0) continue;
            for (int x = 0; x < w; ++x) T(static_cast<Eigen::Index>(r), x) += v * kd(x - x0);
        }
    // Then along y: out = K(:, rows) T with K(y, y0) = k(y - y0).
    Eigen::MatrixXd K(h, static_cast<Eigen::Index>(rows.size()));
    for (int y = 0; y < h; ++y)
        for (std::size_t r = 0; r < rows.size(); ++r) K(y, static_cast<Eigen::Index>(r)) = kd(y - rows[r]);
    const Eigen::MatrixXd out = K * T;
    Map m(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) m.at(x, y) = out(y, x);
    return m;
}

const char* fixation_weighting_name(FixationWeighting w) { return w == FixationWeighting::duration ? "duration" : "participants"; }

FixationWeighting parse_fixation_weighting(const std::string& name) {
    if (name == "participants") return FixationWeighting::participants;
    if (name == "duration") return FixationWeighting::duration;
    throw OptionError("{weighting} must be participants or duration, got \"" + literal_in_option_words(name) + "\"");
}

Map fixation_map(const SelectedFixations& sel, FixationWeighting weighting, double cutoff) {
    const Map raw = weighting == FixationWeighting::duration ? duration_map(sel) : participant_count_map(sel);
    return min_max_normalized(mit_gaussian_blur(raw, cutoff));
}

}  // namespace vistf::attention
