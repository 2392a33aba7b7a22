#include "compute/autotf/color_tf.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include <Eigen/Dense>

#include "engine/util/errors.hpp"

namespace vistf {

namespace {

Eigen::Matrix3d normalizing_transform(const std::array<std::array<double, 2>, 4>& pts) {
    double cx = 0, cy = 0;
    for (const auto& p : pts) { cx += p[0] / 4; cy += p[1] / 4; }
    double d = 0;
    for (const auto& p : pts) d += std::hypot(p[0] - cx, p[1] - cy) / 4;
    const double s = d > 0 ? std::sqrt(2.0) / d : 1.0;
    Eigen::Matrix3d t;
    t << s, 0, -s * cx, 0, s, -s * cy, 0, 0, 1;
    return t;
}

double srgb_encode(double c) { return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1 / 2.4) - 0.055; }
double srgb_decode(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }

// D65 white and the sRGB matrices (IEC 61966-2-1).
constexpr double kXn = 0.95047, kYn = 1.0, kZn = 1.08883;

}  // namespace

Mat3 homography_dlt(const std::array<std::array<double, 2>, 4>& src, const std::array<std::array<double, 2>, 4>& dst) {
    const Eigen::Matrix3d ts = normalizing_transform(src), td = normalizing_transform(dst);
    Eigen::Matrix<double, 8, 9> a = Eigen::Matrix<double, 8, 9>::Zero();
    for (int i = 0; i < 4; ++i) {
        const Eigen::Vector3d x = ts * Eigen::Vector3d(src[i][0], src[i][1], 1), y = td * Eigen::Vector3d(dst[i][0], dst[i][1], 1);
        a.row(2 * i) << 0, 0, 0, -y[2] * x[0], -y[2] * x[1], -y[2] * x[2], y[1] * x[0], y[1] * x[1], y[1] * x[2];
        a.row(2 * i + 1) << y[2] * x[0], y[2] * x[1], y[2] * x[2], 0, 0, 0, -y[0] * x[0], -y[0] * x[1], -y[0] * x[2];
    }
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeFullV);
    const Eigen::VectorXd hv = svd.matrixV().col(8);
    Eigen::Matrix3d hn;
    hn << hv[0], hv[1], hv[2], hv[3], hv[4], hv[5], hv[6], hv[7], hv[8];
    const Eigen::Matrix3d hm = td.inverse() * hn * ts;
    Mat3 h;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) h[r][c] = hm(r, c) / hm(2, 2);
    return h;
}

std::array<double, 2> apply_homography(const Mat3& h, std::array<double, 2> p) {
    const double w = h[2][0] * p[0] + h[2][1] * p[1] + h[2][2];
    return {(h[0][0] * p[0] + h[0][1] * p[1] + h[0][2]) / w, (h[1][0] * p[0] + h[1][1] * p[1] + h[1][2]) / w};
}

std::array<double, 3> lab_to_srgb(std::array<double, 3> lab, bool* in_gamut) {
    const double fy = (lab[0] + 16) / 116, fx = fy + lab[1] / 500, fz = fy - lab[2] / 200;
    auto finv = [](double t) { return t > 6.0 / 29 ? t * t * t : 3 * (6.0 / 29) * (6.0 / 29) * (t - 4.0 / 29); };
    const double x = kXn * finv(fx), y = kYn * finv(fy), z = kZn * finv(fz);
    const double lin[3] = {3.2404542 * x - 1.5371385 * y - 0.4985314 * z, -0.9692660 * x + 1.8760108 * y + 0.0415560 * z,
                           0.0556434 * x - 0.2040259 * y + 1.0572252 * z};
    bool ok = true;
    std::array<double, 3> rgb{};
    for (int k = 0; k < 3; ++k) {
        if (lin[k] < -1e-9 || lin[k] > 1 + 1e-9) ok = false;
        rgb[k] = srgb_encode(std::clamp(lin[k], 0.0, 1.0));
    }
    if (in_gamut) *in_gamut = ok;
    return rgb;
}

std::array<double, 3> srgb_to_lab(std::array<double, 3> rgb) {
    const double r = srgb_decode(rgb[0]), g = srgb_decode(rgb[1]), b = srgb_decode(rgb[2]);
    const double x = (0.4124564 * r + 0.3575761 * g + 0.1804375 * b) / kXn, y = (0.2126729 * r + 0.7151522 * g + 0.0721750 * b) / kYn,
                 z = (0.0193339 * r + 0.1191920 * g + 0.9503041 * b) / kZn;
    auto f = [](double t) { return t > std::pow(6.0 / 29, 3) ? std::cbrt(t) : t / (3 * (6.0 / 29) * (6.0 / 29)) + 4.0 / 29; };
    return {116 * f(y) - 16, 500 * (f(x) - f(y)), 200 * (f(y) - f(z))};
}

std::array<double, 3> lab_to_srgb_in_gamut(std::array<double, 3> lab) {
    bool ok = false;
    auto rgb = lab_to_srgb(lab, &ok);
    if (ok) return rgb;
    // Bisect the chroma scale: same lightness and hue, as saturated as the gamut allows.
    double lo = 0, hi = 1;
    for (int i = 0; i < 40; ++i) {
        const double mid = 0.5 * (lo + hi);
        lab_to_srgb({lab[0], lab[1] * mid, lab[2] * mid}, &ok);
        (ok ? lo : hi) = mid;
    }
    return lab_to_srgb({lab[0], lab[1] * lo, lab[2] * lo});
}

ColorTf color_transfer_function(const std::vector<double>& counts, int width, int height, std::array<int, 2> opacity_bins,
                                const ColorTfParams& cp) {
    if (static_cast<int>(counts.size()) != width * height) throw std::invalid_argument("color_transfer_function: histogram size");
    NcutInput in{width, height, std::vector<float>(counts.size()), std::vector<std::uint8_t>(counts.size())};
    std::size_t populated = 0;
    for (std::size_t i = 0; i < counts.size(); ++i) {
        in.values[i] = static_cast<float>(std::log1p(counts[i]));
        in.valid[i] = counts[i] > 0;  // empty bins are no structure: left out
        populated += in.valid[i];
    }
    NcutParams np = cp.ncut;
    np.k = std::max(1, std::min<int>(cp.segments, static_cast<int>(populated)));
    ColorTf out;
    out.segmentation = normalized_cut(in, np);
    const std::size_t k = out.segmentation.segment_sizes.size();
    // Centroids weighted by log occurrence (eq. 3.22), in bin coordinates.
    std::vector<double> wsum(k, 0), cx(k, 0), cy(k, 0);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * width + x;
            const int l = out.segmentation.labels[i];
            if (l < 0) continue;
            const double w = in.values[i];
            wsum[static_cast<std::size_t>(l)] += w;
            cx[static_cast<std::size_t>(l)] += w * (x + 0.5);
            cy[static_cast<std::size_t>(l)] += w * (y + 0.5);
        }
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (std::size_t s = 0; s < k; ++s) {
        out.centroids.push_back({cx[s] / wsum[s], cy[s] / wsum[s]});
        x0 = std::min(x0, out.centroids.back()[0]);
        x1 = std::max(x1, out.centroids.back()[0]);
        y0 = std::min(y0, out.centroids.back()[1]);
        y1 = std::max(y1, out.centroids.back()[1]);
    }
    // A degenerate box (one segment, or centroids on a line) is widened so the map exists.
    if (x1 - x0 < 1e-6) { x0 -= 0.5; x1 += 0.5; }
    if (y1 - y0 < 1e-6) { y0 -= 0.5; y1 += 0.5; }
    const double e = cp.ab_extent;
    const Mat3 h = homography_dlt({{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}}, {{{-e, -e}, {e, -e}, {e, e}, {-e, e}}});
    for (const auto& c : out.centroids) {
        const auto ab = apply_homography(h, c);
        out.lab.push_back({cp.lightness, ab[0], ab[1]});
        out.rgb.push_back(lab_to_srgb_in_gamut(out.lab.back()));
    }
    // Opacity bins: the majority segment of the histogram cells each one covers.
    const int oi = opacity_bins[0], og = opacity_bins[1];
    out.bin_rgb.assign(static_cast<std::size_t>(oi) * og, {0.5f, 0.5f, 0.5f});
    for (int g = 0; g < og; ++g)
        for (int i = 0; i < oi; ++i) {
            std::map<int, int> votes;
            for (int y = g * height / og; y < (g + 1) * height / og; ++y)
                for (int x = i * width / oi; x < (i + 1) * width / oi; ++x) {
                    const int l = out.segmentation.labels[static_cast<std::size_t>(y) * width + x];
                    if (l >= 0) ++votes[l];
                }
            if (votes.empty()) continue;  // empty cells get no target either: colour unused
            const int best = std::max_element(votes.begin(), votes.end(), [](const auto& a, const auto& b) { return a.second < b.second; })->first;
            const auto& c = out.rgb[static_cast<std::size_t>(best)];
            out.bin_rgb[static_cast<std::size_t>(i + oi * g)] = {static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2])};
        }
    return out;
}

}  // namespace vistf
