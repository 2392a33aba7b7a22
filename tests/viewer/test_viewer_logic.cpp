// The viewer's logic without a window: script checking and camera gestures.
#include <cmath>

#include <gtest/gtest.h>

#include "engine/render/camera.hpp"
#include "engine/util/errors.hpp"
#include "ui/viewer/camera_control.hpp"
#include "ui/viewer/script.hpp"

namespace vistf::viewer {
namespace {

std::string script_error(const std::string& text) {
    try {
        parse_script(text, "s.json");
    } catch (const UsageError& e) {
        return e.what();
    }
    return "";
}

TEST(ViewerScript, ParsesEveryKindOfAction) {
    const auto actions = parse_script(R"([{"open": "a.nii"}, {"tf": "ct-bone"}, {"camera": {"azimuth": 10, "view": "+x", "zoom": 2}},
        {"drag": {"dx": 5, "dy": -3, "button": "middle"}}, {"scroll": 1}, {"panel": "auto-tf"}, {"set": {"name": "window", "value": 40}},
        {"run": "auto-tf"}, {"wait": "auto-tf"}, {"frames": 3}, {"resize": [640, 480]}, {"screenshot": "a.png"},
        {"expect": {"status": "opened"}}, {"save-tf": "t.json"}, {"cancel": "auto-tf"}, {"close": true}])",
                                      "s.json");
    ASSERT_EQ(actions.size(), 16u);
    EXPECT_EQ(actions[2].kind, "camera");
    EXPECT_EQ(actions[2].where, "s.json: action 3");
}

TEST(ViewerScript, NamesTheActionThatIsWrong) {
    EXPECT_NE(script_error(R"([{"open": "a"}, {"opne": "b"}])").find("s.json: action 2: unknown action \"opne\""), std::string::npos);
    EXPECT_NE(script_error(R"([{"set": {"name": "windw", "value": 1}}])").find("unknown setting \"windw\""), std::string::npos);
    EXPECT_NE(script_error(R"([{"panel": "nope"}])").find("\"panel\" is one of file"), std::string::npos);
    EXPECT_NE(script_error(R"([{"frames": 0}])").find("1..100000"), std::string::npos);
    EXPECT_NE(script_error(R"([{"screenshot": "a.jpg"}])").find(".png"), std::string::npos);
    EXPECT_NE(script_error(R"([{"camera": {"azimut": 3}}])").find("unknown camera field \"azimut\""), std::string::npos);
    EXPECT_NE(script_error(R"([{"open": "a", "tf": "b"}])").find("one key"), std::string::npos);
    EXPECT_NE(script_error(R"({"open": "a"})").find("JSON array"), std::string::npos);
    EXPECT_NE(script_error(R"([{"open": )").find("not valid JSON"), std::string::npos);
    EXPECT_NE(script_error(R"([{"drag": {"dx": 1}}])").find("\"drag\" takes"), std::string::npos);
}

TEST(ViewerCamera, DraggingRightTurnsTheAzimuthAndElevationStopsShortOfThePoles) {
    CameraSpec c;
    c.azimuth_deg = 30;
    c.elevation_deg = 20;
    orbit(c, 100, 0);
    EXPECT_NEAR(c.azimuth_deg, 30 - 100 * kOrbitDegreesPerPixel, 1e-9);
    orbit(c, 0, 10000);
    EXPECT_DOUBLE_EQ(c.elevation_deg, 87);
    for (const double dx : {2000.0, -5000.0, 450.0}) {  // wraps into [-180, 180)
        orbit(c, dx, 0);
        EXPECT_GE(c.azimuth_deg, -180) << dx;
        EXPECT_LT(c.azimuth_deg, 180) << dx;
    }
}

TEST(ViewerCamera, OrbitFromAnAxisViewStartsWhereThatViewLooks) {
    const Vec3 extent{100, 120, 80};
    for (const char* v : {"+x", "-x", "+y", "-y"}) {
        CameraSpec axis;
        axis.axis_view = v;
        const Camera a = make_camera(axis, extent), b = make_camera(orbit_equivalent(axis), extent);
        for (int k = 0; k < 3; ++k) {
            EXPECT_NEAR(a.forward[k], b.forward[k], 1e-9) << v;
            EXPECT_NEAR(a.up[k], b.up[k], 1e-9) << v;
        }
    }
    CameraSpec top;
    top.axis_view = "+z";
    const Camera a = make_camera(top, extent), b = make_camera(orbit_equivalent(top), extent);
    EXPECT_GT(a.forward[0] * b.forward[0] + a.forward[1] * b.forward[1] + a.forward[2] * b.forward[2], std::cos(4 * M_PI / 180));
}

TEST(ViewerCamera, ZoomNarrowsTheImageAndPanMovesTheEyeSideways) {
    const Vec3 extent{100, 100, 100};
    CameraSpec c;
    const Camera before = make_camera(c, extent);
    zoom(c, 3);
    EXPECT_NEAR(c.zoom, std::pow(1.15, 3), 1e-12);
    EXPECT_NEAR(make_camera(c, extent).half_extent, before.half_extent / c.zoom, 1e-12);
    zoom(c, 1000);
    EXPECT_DOUBLE_EQ(c.zoom, 50);
    CameraSpec p;
    pan(p, 100, 0, 500);  // dragging right moves the volume right: the eye goes left
    const Camera moved = make_camera(p, extent);
    double along_right = 0;
    for (int k = 0; k < 3; ++k) along_right += (moved.eye[k] - before.eye[k]) * before.right[k];
    EXPECT_LT(along_right, 0);
    EXPECT_NEAR(moved.forward[0], before.forward[0], 1e-12);  // the direction of view is kept
}

}  // namespace
}  // namespace vistf::viewer
