#include "compute/cluster/overview.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "engine/render/camera.hpp"
#include "engine/render/gpu_renderer.hpp"
#include "engine/util/errors.hpp"

namespace vistf {

void validate(const OverviewParams& p) {
    if (!(p.alpha >= 0 && p.alpha <= 0.5)) throw InvalidParameter("alpha", p.alpha, "[0, 0.5]");
    if (!(p.beta >= 0 && p.beta <= 0.1)) throw InvalidParameter("beta", p.beta, "[0, 0.1]");
}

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

std::array<float, 3> rainbow(double t) {
    t = std::clamp(t, 0.0, 1.0);
    // HSL: hue 0 (red) .. 270 (violet), lightness 0.40 .. 0.70, full saturation.
    const double h = 270.0 * t / 60.0, l = 0.40 + 0.30 * t, s = 1.0;
    const double c = (1 - std::fabs(2 * l - 1)) * s, x = c * (1 - std::fabs(std::fmod(h, 2.0) - 1)), m = l - c / 2;
    double r = 0, g = 0, b = 0;
    switch (static_cast<int>(h)) {
        case 0: r = c; g = x; break;
        case 1: r = x; g = c; break;
        case 2: g = c; b = x; break;
        case 3: g = x; b = c; break;
        default: r = x; b = c; break;
    }
    return {static_cast<float>(r + m), static_cast<float>(g + m), static_cast<float>(b + m)};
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
    std::vector<ClusterStyle> styles(product.size());
    for (std::size_t i = 0; i < styles.size(); ++i) {
        const double n = *hi > *lo ? (product[i] - *lo) / (*hi - *lo) : 1.0;
        styles[i].rgb = rainbow(pos[i]);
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
