#include "compute/attention/itti_koch.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "engine/util/errors.hpp"

namespace vistf::attention {

namespace {

constexpr int kLevels = 9;

/// Separable convolution with a symmetric 1-D kernel (taps -r..r), edges clamped.
Map convolve_separable(const Map& m, const std::vector<double>& k) {
    const int r = static_cast<int>(k.size() / 2);
    Map tmp(m.width, m.height), out(m.width, m.height);
#pragma omp parallel for if (m.size() > 20000)
    for (int y = 0; y < m.height; ++y)
        for (int x = 0; x < m.width; ++x) {
            double acc = 0;
            for (int i = -r; i <= r; ++i) acc += k[static_cast<std::size_t>(i + r)] * m.at(std::clamp(x + i, 0, m.width - 1), y);
            tmp.at(x, y) = acc;
        }
#pragma omp parallel for if (m.size() > 20000)
    for (int y = 0; y < m.height; ++y)
        for (int x = 0; x < m.width; ++x) {
            double acc = 0;
            for (int i = -r; i <= r; ++i) acc += k[static_cast<std::size_t>(i + r)] * tmp.at(x, std::clamp(y + i, 0, m.height - 1));
            out.at(x, y) = acc;
        }
    return out;
}

/// One pyramid step: binomial low-pass, then every second pixel (sizes round up).
Map reduce(const Map& m) {
    static const std::vector<double> binomial = {1 / 16.0, 4 / 16.0, 6 / 16.0, 4 / 16.0, 1 / 16.0};
    const Map b = convolve_separable(m, binomial);
    Map out((m.width + 1) / 2, (m.height + 1) / 2);
    for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x) out.at(x, y) = b.at(2 * x, 2 * y);
    return out;
}

std::vector<Map> pyramid(Map level0) {
    std::vector<Map> p;
    p.push_back(std::move(level0));
    while (static_cast<int>(p.size()) < kLevels) p.push_back(reduce(p.back()));
    return p;
}

Map abs_difference(const Map& centre, const Map& surround) {
    const Map s = resized_bilinear(surround, centre.width, centre.height);
    Map d(centre.width, centre.height);
    for (std::size_t i = 0; i < d.size(); ++i) d.v[i] = std::abs(centre.v[i] - s.v[i]);
    return d;
}

/// A map at pyramid level `from` brought to level `to` (reduced or interpolated).
Map to_level(Map m, int from, int to, int w, int h) {
    for (int l = from; l < to; ++l) m = reduce(m);
    return resized_bilinear(m, w, h);
}

void accumulate(Map& acc, const Map& m, double weight = 1.0) {
    if (acc.v.empty()) acc = Map(m.width, m.height);
    for (std::size_t i = 0; i < acc.size(); ++i) acc.v[i] += weight * m.v[i];
}

/// Quadrature Gabor energy at `angle`: sqrt(even^2 + odd^2), the even kernel made zero-mean
/// so that flat regions give no response.
Map gabor_energy(const Map& m, double angle, double wavelength, double sigma) {
    const int r = static_cast<int>(std::ceil(3 * sigma));
    const int n = 2 * r + 1;
    std::vector<double> even(static_cast<std::size_t>(n * n)), odd(even.size());
    const double c = std::cos(angle), s = std::sin(angle);
    double mean_even = 0, envelope_sum = 0;
    for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx) {
            const double u = dx * c + dy * s;
            const double env = std::exp(-(dx * dx + dy * dy) / (2 * sigma * sigma));
            const auto i = static_cast<std::size_t>((dy + r) * n + dx + r);
            even[i] = env * std::cos(2 * std::numbers::pi * u / wavelength);
            odd[i] = env * std::sin(2 * std::numbers::pi * u / wavelength);
            mean_even += even[i];
            envelope_sum += env;
        }
    for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx) {
            const auto i = static_cast<std::size_t>((dy + r) * n + dx + r);
            even[i] -= mean_even / envelope_sum * std::exp(-(dx * dx + dy * dy) / (2 * sigma * sigma));
        }
    Map out(m.width, m.height);
#pragma omp parallel for if (m.size() > 2000)
    for (int y = 0; y < m.height; ++y)
        for (int x = 0; x < m.width; ++x) {
            double e = 0, o = 0;
            for (int dy = -r; dy <= r; ++dy) {
                const int yy = std::clamp(y + dy, 0, m.height - 1);
                for (int dx = -r; dx <= r; ++dx) {
                    const double v = m.at(std::clamp(x + dx, 0, m.width - 1), yy);
                    const auto i = static_cast<std::size_t>((dy + r) * n + dx + r);
                    e += even[i] * v;
                    o += odd[i] * v;
                }
            }
            out.at(x, y) = std::sqrt(e * e + o * o);
        }
    return out;
}

/// Linear ramp to zero over the outer `fraction` of each side: centre-surround differences
/// near the image border compare against clamped (repeated) pixels and are unreliable.
void attenuate_borders(Map& m, double fraction) {
    const int b = static_cast<int>(std::lround(fraction * std::max(m.width, m.height)));
    if (b < 1) return;
    for (int y = 0; y < m.height; ++y)
        for (int x = 0; x < m.width; ++x) {
            const int d = std::min({x, y, m.width - 1 - x, m.height - 1 - y});
            if (d < b) m.at(x, y) *= (d + 1.0) / (b + 1.0);
        }
}

}  // namespace

Map itti_normalize(const Map& m) {
    double hi = 0;
    for (double v : m.v) hi = std::max(hi, v);
    Map n = m;
    if (!(hi > 0)) return Map(m.width, m.height);
    for (double& v : n.v) v = std::max(v, 0.0) / hi;
    // Local maxima over the 3 x 3 neighbourhood, at least 10% of the maximum.
    double sum_maxima = 0, global = 0;
    std::size_t count = 0;
    for (int y = 0; y < n.height; ++y)
        for (int x = 0; x < n.width; ++x) {
            const double v = n.at(x, y);
            if (v < 0.1) continue;
            bool peak = true;
            for (int dy = -1; dy <= 1 && peak; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const int xx = x + dx, yy = y + dy;
                    if ((dx || dy) && xx >= 0 && yy >= 0 && xx < n.width && yy < n.height && n.at(xx, yy) > v) {
                        peak = false;
                        break;
                    }
                }
            if (!peak) continue;
            sum_maxima += v;
            global = std::max(global, v);
            ++count;
        }
    const double others = count > 1 ? (sum_maxima - global) / static_cast<double>(count - 1) : 0.0;
    const double gain = (1 - others) * (1 - others);
    for (double& v : n.v) v *= gain;
    return n;
}

void require_saliency_model(const std::string& model) {
    if (model != "itti") throw OptionError("{model}: only \"itti\" (Itti-Koch-Niebur) is available, got \"" + literal_in_option_words(model) + "\"");
}

IttiKochMaps itti_koch(const RgbImage& image, const IttiKochParams& p) {
    if (p.map_level < 0 || p.map_level > 8) throw InvalidParameter("map-level", p.map_level, "0..8");
    if (p.centre_levels.empty()) throw InvalidParameter("centre-levels", "none", "one or more of 0..7");
    if (p.surround_deltas.empty()) throw InvalidParameter("surround-deltas", "none", "one or more of 1..8");
    for (int c : p.centre_levels)
        for (int d : p.surround_deltas)
            if (c < 0 || d < 1 || c + d >= kLevels)
                throw InvalidParameter("centre-levels", std::to_string(c) + " + " + std::to_string(d), "centre >= 0, delta >= 1, their sum 1..8");
    if (!(p.border_fraction >= 0 && p.border_fraction < 0.5)) throw InvalidParameter("border", p.border_fraction, "[0, 0.5)");
    if (!(p.blur_fraction >= 0 && p.blur_fraction <= 1)) throw InvalidParameter("blur", p.blur_fraction, "[0, 1]");
    const double weights[] = {p.weight_intensity, p.weight_color, p.weight_orientation};
    if (!(weights[0] >= 0 && weights[1] >= 0 && weights[2] >= 0 && weights[0] + weights[1] + weights[2] > 0))
        throw OptionError("{weights} must be the intensity, colour and orientation weights: non-negative, not all zero");
    if (!(p.gabor_wavelength > 0)) throw InvalidParameter("gabor-wavelength", p.gabor_wavelength, "(0, inf)");
    if (!(p.gabor_sigma > 0)) throw InvalidParameter("gabor-sigma", p.gabor_sigma, "(0, inf)");
    const int w = image.width, h = image.height;
    Map I(w, h), RG(w, h), BY(w, h);
    for (std::size_t i = 0; i < I.size(); ++i) {
        I.v[i] = (image.rgb[3 * i] + image.rgb[3 * i + 1] + image.rgb[3 * i + 2]) / 3.0;
        // Opponency relative to the brightest channel (Walther & Koch 2006), zero where the
        // pixel is too dark for its hue to mean anything.
        const double r = image.rgb[3 * i], g = image.rgb[3 * i + 1], b = image.rgb[3 * i + 2], brightest = std::max({r, g, b});
        if (brightest < 0.1) continue;
        RG.v[i] = (r - g) / brightest;
        BY.v[i] = (b - std::min(r, g)) / brightest;
    }
    const auto pI = pyramid(I), pRG = pyramid(RG), pBY = pyramid(BY);
    const int mw = pI[static_cast<std::size_t>(p.map_level)].width, mh = pI[static_cast<std::size_t>(p.map_level)].height;
    auto feature = [&](const std::vector<Map>& pyr, int c, int s) {
        Map d = abs_difference(pyr[static_cast<std::size_t>(c)], pyr[static_cast<std::size_t>(s)]);
        attenuate_borders(d, p.border_fraction);
        return to_level(itti_normalize(d), c, p.map_level, mw, mh);
    };

    Map ci, cc, co;
    for (int c : p.centre_levels)
        for (int d : p.surround_deltas) {
            accumulate(ci, feature(pI, c, c + d));
            accumulate(cc, feature(pRG, c, c + d));
            accumulate(cc, feature(pBY, c, c + d));
        }
    for (int a = 0; a < 4; ++a) {
        std::vector<Map> pO(kLevels);
        for (int l = *std::min_element(p.centre_levels.begin(), p.centre_levels.end()); l < kLevels; ++l)
            pO[static_cast<std::size_t>(l)] = gabor_energy(pI[static_cast<std::size_t>(l)], a * std::numbers::pi / 4, p.gabor_wavelength, p.gabor_sigma);
        Map angle;
        for (int c : p.centre_levels)
            for (int d : p.surround_deltas) accumulate(angle, feature(pO, c, c + d));
        accumulate(co, itti_normalize(angle));
    }
    IttiKochMaps out;
    out.intensity = itti_normalize(ci);
    out.color = itti_normalize(cc);
    out.orientation = itti_normalize(co);
    Map s;
    const double wsum = p.weight_intensity + p.weight_color + p.weight_orientation;
    if (!(wsum > 0)) throw InvalidParameter("the channel weights", "all zero", "weights with a positive sum");
    accumulate(s, out.intensity, p.weight_intensity / wsum);
    accumulate(s, out.color, p.weight_color / wsum);
    accumulate(s, out.orientation, p.weight_orientation / wsum);
    // The final blur runs at the map level (cheap), where sigma is blur_fraction x the
    // larger side in map pixels; then the map is interpolated to the image.
    const double sigma = p.blur_fraction * std::max(mw, mh);
    if (sigma > 0.05) {
        const int r = static_cast<int>(std::ceil(3 * sigma));
        std::vector<double> g(static_cast<std::size_t>(2 * r + 1));
        double gs = 0;
        for (int i = -r; i <= r; ++i) gs += g[static_cast<std::size_t>(i + r)] = std::exp(-i * i / (2 * sigma * sigma));
        for (double& v : g) v /= gs;
        s = convolve_separable(s, g);
    }
    out.saliency = min_max_normalized(resized_bilinear(s, w, h));
    return out;
}

}  // namespace vistf::attention
