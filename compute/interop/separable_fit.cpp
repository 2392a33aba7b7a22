#include "compute/interop/separable_fit.hpp"

#include <algorithm>
#include <cmath>

namespace vistf {

namespace {

// Occurrence weights with a floor, so that empty bins still pull their own values.
std::vector<double> floored(const std::vector<double>& w) {
    const double top = w.empty() ? 0.0 : *std::max_element(w.begin(), w.end());
    const double floor = top > 0 ? 1e-6 * top : 1.0;
    std::vector<double> out(w.size());
    for (std::size_t k = 0; k < w.size(); ++k) out[k] = w[k] + floor;
    return out;
}

// Per intensity bin: the weighted least-squares s for fixed t, clamped to [0, 1].
std::vector<double> scalar_for(const OpacityTable& t, const std::vector<double>& w, const std::vector<double>& grad) {
    std::vector<double> s(t.intensity_bins, 0.0);
    for (std::uint32_t i = 0; i < t.intensity_bins; ++i) {
        double num = 0, den = 0;
        for (std::uint32_t g = 0; g < t.gradient_bins; ++g) {
            const double wk = w[i + std::size_t{t.intensity_bins} * g];
            num += wk * t.at(i, g) * grad[g];
            den += wk * grad[g] * grad[g];
        }
        s[i] = den > 0 ? std::clamp(num / den, 0.0, 1.0) : 0.0;
    }
    return s;
}

}  // namespace

SeparableOpacity fit_separable(const OpacityTable& t, int iterations) {
    const auto w = floored(t.weights);
    SeparableOpacity f;
    f.gradient.assign(t.gradient_bins, 1.0);
    for (int it = 0; it < iterations; ++it) {
        f.scalar = scalar_for(t, w, f.gradient);
        for (std::uint32_t g = 0; g < t.gradient_bins; ++g) {
            double num = 0, den = 0;
            for (std::uint32_t i = 0; i < t.intensity_bins; ++i) {
                const double wk = w[i + std::size_t{t.intensity_bins} * g];
                num += wk * t.at(i, g) * f.scalar[i];
                den += wk * f.scalar[i] * f.scalar[i];
            }
            f.gradient[g] = den > 0 ? std::max(0.0, num / den) : 0.0;
        }
        // Scale so that max t = 1 (Slicer's gradient opacity is a fraction); s takes the rest.
        const double top = *std::max_element(f.gradient.begin(), f.gradient.end());
        if (!(top > 0)) {
            f.gradient.assign(t.gradient_bins, 1.0);
            break;
        }
        for (auto& v : f.gradient) v /= top;
    }
    f.scalar = scalar_for(t, w, f.gradient);
    return f;
}

std::vector<double> fit_one_d(const OpacityTable& t) {
    return scalar_for(t, floored(t.weights), std::vector<double>(t.gradient_bins, 1.0));
}

double power_factor(double exponent, double normalised_gradient) {
    return exponent == 0 ? 1.0 : std::pow(std::clamp(normalised_gradient, 0.0, 1.0), exponent);
}

PowerOpacity fit_gradient_power(const OpacityTable& t) {
    const auto w = floored(t.weights);
    PowerOpacity best;
    double best_error = INFINITY;
    for (int k = 0; k <= 80; ++k) {
        const double gamma = 0.05 * k;
        std::vector<double> grad(t.gradient_bins);
        for (std::uint32_t g = 0; g < t.gradient_bins; ++g) grad[g] = power_factor(gamma, (g + 0.5) / t.gradient_bins);
        const auto s = scalar_for(t, w, grad);
        double error = 0;
        for (std::uint32_t g = 0; g < t.gradient_bins; ++g)
            for (std::uint32_t i = 0; i < t.intensity_bins; ++i) {
                const double d = t.at(i, g) - s[i] * grad[g];
                error += w[i + std::size_t{t.intensity_bins} * g] * d * d;
            }
        if (error < best_error) {
            best_error = error;
            best = {gamma, s};
        }
    }
    return best;
}

std::vector<std::array<double, 3>> opacity_weighted_colour(const std::vector<std::array<float, 4>>& rgba, std::uint32_t intensity_bins,
                                                           std::uint32_t gradient_bins) {
    std::vector<std::array<double, 3>> out(intensity_bins);
    for (std::uint32_t i = 0; i < intensity_bins; ++i) {
        std::array<double, 3> weighted{}, plain{};
        double total = 0;
        for (std::uint32_t g = 0; g < gradient_bins; ++g) {
            const auto& c = rgba[i + std::size_t{intensity_bins} * g];
            for (int k = 0; k < 3; ++k) {
                weighted[k] += c[3] * c[k];
                plain[k] += c[k] / gradient_bins;
            }
            total += c[3];
        }
        for (int k = 0; k < 3; ++k) out[i][k] = total > 0 ? std::clamp(weighted[k] / total, 0.0, 1.0) : plain[k];
    }
    return out;
}

}  // namespace vistf
