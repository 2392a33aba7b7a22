// The 2-D TF editor's widgets (engine/tf/tf_widgets.hpp): shapes, how overlapping widgets
// combine, and their round trip through a TF file.
#include <cmath>

#include <gtest/gtest.h>

#include "engine/tf/tf_widgets.hpp"
#include "engine/util/errors.hpp"

using namespace vistf;

namespace {

TfWidget box(double x, double y, double hx, double hy, std::array<float, 4> rgba) {
    return {TfWidget::Shape::rectangle, {x, y}, {hx, hy}, rgba};
}

}  // namespace

TEST(TfWidgets, RectanglesAreFlatAndGaussiansFallOff) {
    const TfWidget r = box(0.5, 0.5, 0.1, 0.2, {1, 0, 0, 0.6f});
    EXPECT_FLOAT_EQ(widget_opacity(r, 0.55, 0.65), 0.6f);
    EXPECT_EQ(widget_opacity(r, 0.61, 0.5), 0.0);
    const TfWidget g{TfWidget::Shape::gaussian, {0.3, 0.4}, {0.05, 0.1}, {0, 1, 0, 0.8f}};
    EXPECT_NEAR(widget_opacity(g, 0.3, 0.4), 0.8, 1e-7);
    EXPECT_NEAR(widget_opacity(g, 0.35, 0.4), 0.8 * std::exp(-0.5), 1e-7);  // one sigma along x
    EXPECT_NEAR(widget_opacity(g, 0.3, 0.6), 0.8 * std::exp(-2.0), 1e-7);   // two along y
}

TEST(TfWidgets, OverlapsCombineAsIndependentLayers) {
    // Two boxes over the left and right halves that overlap in the middle fifth.
    const std::vector<TfWidget> w{box(0.3, 0.5, 0.3, 0.5, {1, 0, 0, 0.5f}), box(0.7, 0.5, 0.3, 0.5, {0, 0, 1, 0.5f})};
    const TransferFunction tf = from_widgets(w, 10, 4);
    ASSERT_EQ(tf.rgba.size(), 40u);
    const auto& only_red = tf.at(1, 2);
    EXPECT_FLOAT_EQ(only_red[3], 0.5f);
    EXPECT_FLOAT_EQ(only_red[0], 1.0f);
    const auto& both = tf.at(5, 0);  // bin centre 0.55: inside both
    EXPECT_FLOAT_EQ(both[3], 0.75f);  // 1 - (1 - 0.5)^2
    EXPECT_FLOAT_EQ(both[0], 0.5f);
    EXPECT_FLOAT_EQ(both[2], 0.5f);
    const std::vector<std::array<float, 4>> clear(16, {0, 0, 0, 0});
    EXPECT_EQ(from_widgets({}, 8, 2).rgba, clear);
}

TEST(TfWidgets, FileRoundTripKeepsTheWidgetsAndTheirBins) {
    const std::vector<TfWidget> w{box(0.4, 0.3, 0.1, 0.2, {0.9f, 0.8f, 0.7f, 0.4f}), {TfWidget::Shape::gaussian, {0.7, 0.6}, {0.05, 0.1}, {0.2f, 0.5f, 1, 0.9f}}};
    TransferFunction tf = from_widgets(w, 64, 16);
    tf.intensity_domain = std::array<double, 2>{-1000, 3000};
    const TransferFunction back = parse_transfer_function(to_json(tf), "round trip");
    EXPECT_EQ(back.rgba, tf.rgba);
    EXPECT_EQ(back.widgets, tf.widgets);
    const auto again = parse_widgets(back.widgets, "round trip");
    ASSERT_EQ(again.size(), 2u);
    EXPECT_EQ(again[1].shape, TfWidget::Shape::gaussian);
    EXPECT_EQ(again[1].centre, w[1].centre);
    // A file may give the widgets alone: the bins are drawn from them (256 x 64 by default).
    const TransferFunction drawn = parse_transfer_function({{"widgets", widgets_to_json(w)}}, "widgets only");
    EXPECT_EQ(drawn.intensity_bins, 256u);
    EXPECT_EQ(drawn.gradient_bins, 64u);
    EXPECT_EQ(drawn.rgba, from_widgets(w).rgba);
}

TEST(TfWidgets, BadWidgetsAreInputErrorsNamingTheWidget) {
    auto message = [](const nlohmann::json& widgets) {
        try {
            parse_transfer_function({{"widgets", widgets}}, "tf.json");
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    const nlohmann::json good = widgets_to_json({box(0.5, 0.5, 0.1, 0.1, {1, 1, 1, 1})});
    nlohmann::json shape = good, centre = good, size = good, rgba = good;
    shape[0]["shape"] = "circle";
    centre[0]["centre"] = {1.5, 0.5};
    size[0]["half_size"] = {0.0, 0.1};
    rgba[0]["rgba"] = {1, 1, 1, 2};
    EXPECT_NE(message(shape).find("widget 0: \"shape\""), std::string::npos) << message(shape);
    EXPECT_NE(message(centre).find("outside [0, 1]"), std::string::npos) << message(centre);
    EXPECT_NE(message(size).find("\"half_size\""), std::string::npos) << message(size);
    EXPECT_NE(message(rgba).find("outside [0, 1]"), std::string::npos) << message(rgba);
    EXPECT_NE(message(nlohmann::json::object()).find("must be an array"), std::string::npos);
}
