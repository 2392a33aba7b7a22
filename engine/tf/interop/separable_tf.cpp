#include "engine/tf/interop/separable_tf.hpp"

#include <algorithm>
#include <cmath>

#include "engine/util/errors.hpp"

namespace vistf {

namespace {

// No data value reaches this; beyond it spans and bin widths overflow.
constexpr double kLargestPosition = 1e12;
constexpr std::uint32_t kMostBins = 1u << 20;

// vtkPiecewiseFunction's segment shape: t in [0, 1] between two points, moved by the
// midpoint, then linear (sharpness 0), a step (1) or a Hermite curve between.
double shaped(double t, double midpoint, double sharpness, double v0, double v1) {
    const double m = std::clamp(midpoint, 1e-5, 1 - 1e-5);
    t = t < m ? 0.5 * t / m : 0.5 + 0.5 * (t - m) / (1 - m);
    if (sharpness > 0.99) return t < 0.5 ? v0 : v1;
    if (sharpness < 0.01) return v0 + (v1 - v0) * t;
    t = t < 0.5 ? 0.5 * std::pow(2 * t, 1 + 10 * sharpness) : 1 - 0.5 * std::pow(2 * (1 - t), 1 + 10 * sharpness);
    const double t2 = t * t, t3 = t2 * t;
    const double slope = (v1 - v0) * (1 - sharpness);
    const double v = (2 * t3 - 3 * t2 + 1) * v0 + (-2 * t3 + 3 * t2) * v1 + (t3 - 2 * t2 + t) * slope + (t3 - t2) * slope;
    return std::clamp(v, std::min(v0, v1), std::max(v0, v1));
}

template <class P, class F>
auto evaluate_points(const std::vector<P>& pts, double x, F value) {
    if (x <= pts.front().x) return value(pts.front());
    if (x >= pts.back().x) return value(pts.back());
    const auto hi = std::upper_bound(pts.begin(), pts.end(), x, [](double v, const P& p) { return v < p.x; });
    const P& a = *(hi - 1);
    const P& b = *hi;
    const double t = b.x > a.x ? (x - a.x) / (b.x - a.x) : 1.0;
    auto va = value(a), vb = value(b);
    using V = decltype(va);
    if constexpr (std::is_same_v<V, double>) {
        return shaped(t, a.midpoint, a.sharpness, va, vb);
    } else {
        V out{};
        for (std::size_t c = 0; c < out.size(); ++c) out[c] = shaped(t, a.midpoint, a.sharpness, va[c], vb[c]);
        return out;
    }
}

double narrowest_segment(double lo, double hi, const std::vector<double>& xs) {
    double gap = hi - lo;
    for (std::size_t k = 1; k < xs.size(); ++k)
        if (xs[k] > xs[k - 1]) gap = std::min(gap, xs[k] - xs[k - 1]);
    return gap;
}

std::uint32_t bins_for(double span, double gap, std::uint32_t least) {
    if (!(gap > 0) || !(span > 0)) return least;
    const double wanted = std::ceil(4 * span / gap);
    if (!std::isfinite(wanted)) return 4096;
    return static_cast<std::uint32_t>(std::clamp(wanted, double(least), 4096.0));
}

}  // namespace

void validate(const SeparableTf& s, const std::string& where, bool need_opacity) {
    auto check = [&](const char* what, std::size_t n, auto x_of, auto values_ok) {
        for (std::size_t k = 0; k < n; ++k) {
            const std::string at = where + ": " + what + " point " + std::to_string(k + 1);
            if (!std::isfinite(x_of(k))) throw InputError(at + " has a position that is not a finite number");
            if (std::abs(x_of(k)) > kLargestPosition) throw InputError(at + ": position " + std::to_string(x_of(k)) + " is beyond +-1e12, no data value");
            if (k > 0 && x_of(k) < x_of(k - 1)) throw InputError(at + ": positions must not go down (" + std::to_string(x_of(k)) + " after " + std::to_string(x_of(k - 1)) + ")");
            if (!values_ok(k)) throw InputError(at + " has a value outside [0, 1] or a midpoint or sharpness outside [0, 1]");
        }
    };
    auto in01 = [](double v) { return v >= 0 && v <= 1; };
    auto fn_ok = [&](const std::vector<FunctionPoint>& p) {
        return [&](std::size_t k) { return in01(p[k].y) && in01(p[k].midpoint) && in01(p[k].sharpness); };
    };
    check("scalar opacity", s.scalar_opacity.size(), [&](std::size_t k) { return s.scalar_opacity[k].x; }, fn_ok(s.scalar_opacity));
    check("gradient opacity", s.gradient_opacity.size(), [&](std::size_t k) { return s.gradient_opacity[k].x; }, fn_ok(s.gradient_opacity));
    check("colour", s.color.size(), [&](std::size_t k) { return s.color[k].x; },
          [&](std::size_t k) { const auto& c = s.color[k]; return in01(c.rgb[0]) && in01(c.rgb[1]) && in01(c.rgb[2]) && in01(c.midpoint) && in01(c.sharpness); });
    if (need_opacity && s.scalar_opacity.empty()) throw InputError(where + ": the scalar opacity has no point");
    if (s.color.empty()) throw InputError(where + ": the colour function has no point");
    if (s.opacity_unit_mm && !(*s.opacity_unit_mm > 0 && std::isfinite(*s.opacity_unit_mm)))
        throw InputError(where + ": the scalar opacity unit distance must be a length above 0");
    for (double v : {s.ambient, s.diffuse, s.specular})
        if (!in01(v)) throw InputError(where + ": ambient, diffuse and specular must be in [0, 1]");
    if (!(s.specular_power >= 0 && std::isfinite(s.specular_power))) throw InputError(where + ": the specular power must be 0 or more");
    for (double v : s.effective_range)
        if (!std::isfinite(v)) throw InputError(where + ": the effective range must be finite");
    if (s.interpolation < 0 || s.interpolation > 2) throw InputError(where + ": the interpolation must be 0 (nearest), 1 (linear) or 2 (cubic)");
}

double evaluate(const std::vector<FunctionPoint>& points, double x) {
    if (points.empty()) return 1.0;
    return evaluate_points(points, x, [](const FunctionPoint& p) { return p.y; });
}

std::array<double, 3> evaluate(const std::vector<ColorPoint>& points, double x) {
    if (points.empty()) return {1, 1, 1};
    return evaluate_points(points, x, [](const ColorPoint& p) { return p.rgb; });
}

double opacity_for_length(double a, double from_mm, double to_mm) {
    if (a <= 0) return 0;
    if (a >= 1) return 1;
    return from_mm == to_mm ? a : 1.0 - std::pow(1.0 - a, to_mm / from_mm);
}

SeparableTf with_opacity_unit(SeparableTf s, double mm) {
    if (s.opacity_unit_mm && *s.opacity_unit_mm != mm)
        for (auto& p : s.scalar_opacity) p.y = opacity_for_length(p.y, *s.opacity_unit_mm, mm);
    s.opacity_unit_mm = mm;
    return s;
}

TransferFunction sample_separable(const SeparableTf& s) {
    std::vector<double> xs;
    for (const auto& p : s.scalar_opacity) xs.push_back(p.x);
    for (const auto& p : s.color) xs.push_back(p.x);
    std::sort(xs.begin(), xs.end());
    if (xs.empty()) throw InputError(s.name + ": no scalar-opacity or colour points");
    double lo = xs.front(), hi = xs.back();
    if (!(hi > lo)) hi = lo + std::max(1.0, 1e-6 * std::abs(lo));  // one point: a constant over a small span
    bool constant_gradient = true;
    for (const auto& p : s.gradient_opacity) constant_gradient &= p.y == s.gradient_opacity.front().y;
    const double gradient_max = s.gradient_opacity.empty() ? 0.0 : s.gradient_opacity.back().x;
    const bool two_d = !constant_gradient && gradient_max > 0;

    TransferFunction tf;
    tf.intensity_bins = bins_for(hi - lo, narrowest_segment(lo, hi, xs), 256);
    std::vector<double> gx;
    for (const auto& p : s.gradient_opacity) gx.push_back(p.x);
    // At most kMostBins in all (16 MiB of RGBA), whatever a small file asks for.
    const std::uint32_t most_gradient_bins = std::max<std::uint32_t>(1, kMostBins / tf.intensity_bins);
    tf.gradient_bins = two_d ? std::min(bins_for(gradient_max, narrowest_segment(0, gradient_max, gx), 64), most_gradient_bins) : 1;
    tf.intensity_domain = std::array<double, 2>{lo, hi};
    if (two_d) {
        tf.gradient_max = gradient_max;
        tf.gradient_unit = TransferFunction::GradientUnit::mean_voxel;
    }
    tf.opacity_unit_mm = s.opacity_unit_mm;
    const double constant = s.gradient_opacity.empty() ? 1.0 : std::clamp(s.gradient_opacity.front().y, 0.0, 1.0);
    tf.rgba.resize(tf.bin_count());
    for (std::uint32_t i = 0; i < tf.intensity_bins; ++i) {
        const double x = lo + (i + 0.5) * (hi - lo) / tf.intensity_bins;
        const auto rgb = evaluate(s.color, x);
        const double a = std::clamp(evaluate(s.scalar_opacity, x), 0.0, 1.0);
        for (std::uint32_t g = 0; g < tf.gradient_bins; ++g) {
            const double t = two_d ? std::clamp(evaluate(s.gradient_opacity, (g + 0.5) * gradient_max / tf.gradient_bins), 0.0, 1.0) : constant;
            auto& c = tf.rgba[i + std::size_t{tf.intensity_bins} * g];
            for (int k = 0; k < 3; ++k) c[k] = static_cast<float>(std::clamp(rgb[k], 0.0, 1.0));
            c[3] = static_cast<float>(a * t);
        }
    }
    return tf;
}

nlohmann::json to_json(const SeparableTf& s) {
    auto fn = [](const std::vector<FunctionPoint>& pts) {
        nlohmann::json a = nlohmann::json::array();
        for (const auto& p : pts) a.push_back({p.x, p.y, p.midpoint, p.sharpness});
        return a;
    };
    nlohmann::json color = nlohmann::json::array();
    for (const auto& p : s.color) color.push_back({p.x, p.rgb[0], p.rgb[1], p.rgb[2], p.midpoint, p.sharpness});
    return {{"name", s.name},
            {"scalar_opacity", fn(s.scalar_opacity)},
            {"gradient_opacity", fn(s.gradient_opacity)},
            {"color", color},
            {"opacity_unit_mm", s.opacity_unit_mm ? nlohmann::json(*s.opacity_unit_mm) : nlohmann::json(nullptr)},
            {"interpolation", s.interpolation},
            {"shade", s.shade},
            {"ambient", s.ambient},
            {"diffuse", s.diffuse},
            {"specular", s.specular},
            {"specular_power", s.specular_power},
            {"effective_range", s.effective_range}};
}

SeparableTf separable_from_json(const nlohmann::json& j, const std::string& where) {
    try {
        SeparableTf s;
        s.name = j.at("name").get<std::string>();
        auto fn = [&](const char* key) {
            std::vector<FunctionPoint> pts;
            for (const auto& p : j.at(key)) pts.push_back({p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>(), p.at(3).get<double>()});
            return pts;
        };
        s.scalar_opacity = fn("scalar_opacity");
        s.gradient_opacity = fn("gradient_opacity");
        for (const auto& p : j.at("color"))
            s.color.push_back({p.at(0).get<double>(), {p.at(1).get<double>(), p.at(2).get<double>(), p.at(3).get<double>()}, p.at(4).get<double>(), p.at(5).get<double>()});
        if (j.at("opacity_unit_mm").is_null()) s.opacity_unit_mm.reset();
        else s.opacity_unit_mm = j.at("opacity_unit_mm").get<double>();
        s.interpolation = j.at("interpolation").get<int>();
        s.shade = j.at("shade").get<bool>();
        s.ambient = j.at("ambient").get<double>();
        s.diffuse = j.at("diffuse").get<double>();
        s.specular = j.at("specular").get<double>();
        s.specular_power = j.at("specular_power").get<double>();
        s.effective_range = j.at("effective_range").get<std::vector<double>>();
        return s;
    } catch (const nlohmann::json::exception& e) {
        throw InputError(where + ": the kept functions are malformed (" + e.what() + ")");
    }
}

}  // namespace vistf
