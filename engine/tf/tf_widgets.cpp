#include "engine/tf/tf_widgets.hpp"

#include <cmath>

#include "engine/util/errors.hpp"

namespace vistf {

double widget_opacity(const TfWidget& w, double x, double y) {
    const double dx = (x - w.centre[0]) / w.half_size[0], dy = (y - w.centre[1]) / w.half_size[1];
    if (w.shape == TfWidget::Shape::rectangle) return std::fabs(dx) <= 1 && std::fabs(dy) <= 1 ? w.rgba[3] : 0.0;
    return w.rgba[3] * std::exp(-0.5 * (dx * dx + dy * dy));
}

TransferFunction from_widgets(const std::vector<TfWidget>& widgets, std::uint32_t ni, std::uint32_t ng) {
    TransferFunction tf;
    tf.intensity_bins = ni;
    tf.gradient_bins = ng;
    tf.rgba.assign(std::size_t{ni} * ng, {0, 0, 0, 0});
    for (std::uint32_t g = 0; g < ng; ++g)
        for (std::uint32_t i = 0; i < ni; ++i) {
            const double x = (i + 0.5) / ni, y = ng > 1 ? (g + 0.5) / ng : 0.5;
            double transparency = 1, weight = 0;
            std::array<double, 3> colour{0, 0, 0};
            for (const TfWidget& w : widgets) {
                const double a = widget_opacity(w, x, y);
                if (a <= 0) continue;
                transparency *= 1 - a;
                weight += a;
                for (int c = 0; c < 3; ++c) colour[c] += a * w.rgba[c];
            }
            if (weight <= 0) continue;
            auto& out = tf.rgba[i + std::size_t{ni} * g];
            for (int c = 0; c < 3; ++c) out[c] = static_cast<float>(colour[c] / weight);
            out[3] = static_cast<float>(1 - transparency);
        }
    tf.widgets = widgets_to_json(widgets);
    return tf;
}

nlohmann::json widgets_to_json(const std::vector<TfWidget>& widgets) {
    nlohmann::json j = nlohmann::json::array();
    for (const TfWidget& w : widgets)
        j.push_back({{"shape", w.shape == TfWidget::Shape::rectangle ? "rectangle" : "gaussian"},
                     {"centre", w.centre},
                     {"half_size", w.half_size},
                     {"rgba", w.rgba}});
    return j;
}

std::vector<TfWidget> parse_widgets(const nlohmann::json& j, const std::string& name) {
    if (!j.is_array()) throw InputError(name + ": \"widgets\" must be an array");
    std::vector<TfWidget> out;
    for (std::size_t k = 0; k < j.size(); ++k) {
        const std::string where = name + ": widget " + std::to_string(k);
        const auto& w = j[k];
        if (!w.is_object() || !w.contains("shape") || !w.contains("centre") || !w.contains("half_size") || !w.contains("rgba"))
            throw InputError(where + " needs \"shape\", \"centre\", \"half_size\" and \"rgba\"");
        TfWidget t;
        if (w["shape"] == "rectangle") t.shape = TfWidget::Shape::rectangle;
        else if (w["shape"] == "gaussian") t.shape = TfWidget::Shape::gaussian;
        else throw InputError(where + ": \"shape\" must be \"rectangle\" or \"gaussian\"");
        for (const char* key : {"centre", "half_size"}) {
            const auto& v = w[key];
            if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number()) throw InputError(where + ": \"" + key + "\" must be [x, y]");
            for (int a = 0; a < 2; ++a) {
                const double x = v[a].get<double>();
                const bool centre = key == std::string("centre");
                if (centre ? !(x >= 0 && x <= 1) : !(x > 0 && x <= 10))
                    throw InputError(where + ": \"" + key + "\" value " + std::to_string(x) + (centre ? " is outside [0, 1]" : " is not in (0, 10]"));
                (centre ? t.centre : t.half_size)[a] = x;
            }
        }
        t.rgba = parse_tf_rgba(w["rgba"], where);
        out.push_back(t);
    }
    return out;
}

}  // namespace vistf
