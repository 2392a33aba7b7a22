#include "compute/cluster/overview.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Dense>

#include "engine/render/camera.hpp"
#include "engine/render/gpu_renderer.hpp"
#include "engine/util/errors.hpp"

namespace vistf {

void validate(const OverviewParams& p) {
    if (!(p.alpha >= 0 && p.alpha <= 0.5)) throw InvalidParameter("alpha", p.alpha, "[0, 0.5]");
    if (!(p.beta >= 0 && p.beta <= 0.1)) throw InvalidParameter("beta", p.beta, "[0, 0.1]");
    validate(p.balance);
}

std::optional<OverviewParams::Style> parse_overview_style(const std::string& name) {
    if (name == "eq411") return OverviewParams::Style::eq411;
    if (name == "visibility") return OverviewParams::Style::visibility;
    return std::nullopt;
}

const char* name_of(OverviewParams::Style style) { return style == OverviewParams::Style::eq411 ? "eq411" : "visibility"; }

std::vector<double> mds_positions(const ClusterCentres& c, const std::vector<double>& mean_intensity) {
    const int k = c.k;
    std::vector<double> pos(static_cast<std::size_t>(k), 0.5);
    if (k < 2) return pos;
    Eigen::MatrixXd d2(k, k);
    for (int i = 0; i < k; ++i)
        for (int j = 0; j < k; ++j) {
            double s = 0;
            for (int d = 0; d < c.dims; ++d) s += (c.centre(i)[d] - c.centre(j)[d]) * static_cast<double>(c.centre(i)[d] - c.centre(j)[d]);
            d2(i, j) = s;
        }
    // B = -1/2 J D^2 J with J the centring matrix; the leading eigenvector scaled by sqrt(lambda).
    const Eigen::MatrixXd J = Eigen::MatrixXd::Identity(k, k) - Eigen::MatrixXd::Constant(k, k, 1.0 / k);
    const Eigen::MatrixXd B = -0.5 * J * d2 * J;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(B);
    Eigen::VectorXd x = eig.eigenvectors().col(k - 1) * std::sqrt(std::max(0.0, eig.eigenvalues()[k - 1]));
    const double lo = x.minCoeff(), hi = x.maxCoeff();
    if (!(hi > lo)) return pos;
    const auto darkest = std::min_element(mean_intensity.begin(), mean_intensity.end()) - mean_intensity.begin();
    const bool flip = x[darkest] > 0.5 * (lo + hi);
    for (int i = 0; i < k; ++i) {
        const double t = (x[i] - lo) / (hi - lo);
        pos[i] = flip ? 1 - t : t;
    }
    return pos;
}

std::array<double, 3> cielab(const std::array<float, 3>& srgb) {
    const auto linear = [](double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); };
    const double r = linear(srgb[0]), g = linear(srgb[1]), b = linear(srgb[2]);
    // sRGB -> XYZ, relative to the D65 white.
    const double x = (0.4124564 * r + 0.3575761 * g + 0.1804375 * b) / 0.95047, y = 0.2126729 * r + 0.7151522 * g + 0.0721750 * b,
                 z = (0.0193339 * r + 0.1191920 * g + 0.9503041 * b) / 1.08883;
    const auto f = [](double t) { return t > 216.0 / 24389.0 ? std::cbrt(t) : (24389.0 / 27.0 * t + 16) / 116; };
    return {116 * f(y) - 16, 500 * (f(x) - f(y)), 200 * (f(y) - f(z))};
}

std::vector<std::array<float, 3>> distinct_colours(int k) {
    std::vector<std::array<float, 3>> rgb;
    std::vector<std::array<double, 3>> lab;
    constexpr int levels = 16;
    for (int r = 0; r < levels; ++r)
        for (int g = 0; g < levels; ++g)
            for (int b = 0; b < levels; ++b) {
                const std::array<float, 3> c{r / float(levels - 1), g / float(levels - 1), b / float(levels - 1)};
                const auto l = cielab(c);
                if (l[0] < 40 || l[0] > 92 || std::hypot(l[1], l[2]) < 20) continue;
                rgb.push_back(c);
                lab.push_back(l);
            }
    const auto distance = [&](std::size_t i, std::size_t j) { return std::hypot(lab[i][0] - lab[j][0], lab[i][1] - lab[j][1], lab[i][2] - lab[j][2]); };
    // Farthest-point selection from the most chromatic candidate: each next colour is the one
    // farthest from all chosen so far (ties to the lowest index), which keeps the closest pair apart.
    std::vector<std::size_t> chosen;
    std::size_t first = 0;
    for (std::size_t i = 1; i < lab.size(); ++i)
        if (std::hypot(lab[i][1], lab[i][2]) > std::hypot(lab[first][1], lab[first][2])) first = i;
    std::vector<double> nearest(lab.size(), std::numeric_limits<double>::infinity());
    for (std::size_t next = first; static_cast<int>(chosen.size()) < k && static_cast<int>(chosen.size()) < static_cast<int>(lab.size());) {
        chosen.push_back(next);
        for (std::size_t i = 0; i < lab.size(); ++i) nearest[i] = std::min(nearest[i], distance(i, next));
        next = static_cast<std::size_t>(std::max_element(nearest.begin(), nearest.end()) - nearest.begin());
    }
    // Hue from red (about 20 degrees in CIELAB) round through yellow, green, blue and violet.
    const auto hue = [&](std::size_t i) {
        const double h = std::atan2(lab[i][2], lab[i][1]) * 180 / std::numbers::pi - 20;
        return h < 0 ? h + 360 : h;
    };
    std::sort(chosen.begin(), chosen.end(), [&](std::size_t a, std::size_t b) { return hue(a) < hue(b) || (hue(a) == hue(b) && a < b); });
    std::vector<std::array<float, 3>> out;
    for (const std::size_t i : chosen) out.push_back(rgb[i]);
    while (static_cast<int>(out.size()) < k) out.push_back(out[out.size() % chosen.size()]);  // more than the grid holds: repeat
    return out;
}

std::vector<ClusterStyle> overview_styles(const ClusterCentres& centres, const std::vector<double>& mean_intensity,
                                          const std::vector<double>& mean_gradient, const OverviewParams& p) {
    validate(p);
    const std::vector<double> pos = mds_positions(centres, mean_intensity);
    // N over the clusters: the product int x gmag shifted so the least intense cluster is 0
    // (CT intensities are negative in air).
    const double int_min = *std::min_element(mean_intensity.begin(), mean_intensity.end());
    std::vector<double> product(mean_intensity.size());
    for (std::size_t i = 0; i < product.size(); ++i) product[i] = (mean_intensity[i] - int_min) * mean_gradient[i];
    const auto [lo, hi] = std::minmax_element(product.begin(), product.end());
    // The palette in hue order handed out along the MDS order (ties to the lower id).
    std::vector<std::size_t> order(product.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return pos[a] < pos[b]; });
    const std::vector<std::array<float, 3>> palette = distinct_colours(static_cast<int>(order.size()));
    std::vector<ClusterStyle> styles(product.size());
    for (std::size_t rank = 0; rank < order.size(); ++rank) styles[order[rank]].rgb = palette[rank];
    for (std::size_t i = 0; i < styles.size(); ++i) {
        const double n = *hi > *lo ? (product[i] - *lo) / (*hi - *lo) : 1.0;
        styles[i].opacity = static_cast<float>(p.alpha * n + p.beta);
    }
    return styles;
}

LabelHook cluster_label_hook(std::vector<std::uint16_t> ids, const std::vector<ClusterStyle>& styles, double step) {
    LabelHook hook;
    hook.ids = std::move(ids);
    hook.replace = true;
    hook.rgba.assign(styles.size() + 1, {0, 0, 0, 0});
    for (std::size_t i = 0; i < styles.size(); ++i) {
        const double a = std::clamp(static_cast<double>(styles[i].opacity), 0.0, 1.0);
        hook.rgba[i + 1] = {styles[i].rgb[0], styles[i].rgb[1], styles[i].rgb[2], a > 0 ? static_cast<float>(1.0 - std::pow(1.0 - a, step)) : 0.0f};
    }
    return hook;
}

RgbaImage render_clusters(const gpu::Context& ctx, const VolumeRenderData& vol, const RenderSettings& settings, const CameraSpec& camera) {
    if (!vol.labels) throw std::invalid_argument("render_clusters: the volume has no label hook");
    TransferFunction none;  // the label table replaces the TF; a 1-bin transparent one
    none.intensity_bins = 1;
    none.rgba.assign(1, {0, 0, 0, 0});
    return render_view(ctx, vol, none, settings, camera);
}

}  // namespace vistf
