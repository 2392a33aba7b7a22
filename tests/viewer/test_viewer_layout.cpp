// The viewer's layout (issue 36 item 6): the window's views and slices, the panel's tabs in
// rows, fields beside their labels, the segmented histogram at a size where its labels can
// be read; text wrapped at spaces, never inside a number; and scripted runs at the default
// window size whose frame log lists everything the panel could not show whole.
#include <algorithm>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/paths.hpp"
#include "tests/support/rules_phantom.hpp"
#include "tests/support/run_cli.hpp"
#include "tests/viewer/viewer_runner.hpp"
#include "ui/viewer/layout.hpp"
#include "ui/viewer/slice_fit.hpp"

namespace vistf::viewer {
namespace {

// Dear ImGui's default font (ProggyClean, 13 px) is 7 px per character; a tab adds its frame
// padding (4 px) on both sides, and tabs are 4 px apart.
float tab_width(const std::string& label) { return 7.0f * static_cast<float>(label.size()) + 8.0f; }

TEST(ViewerLayout, TabsThatDoNotFitOneRowFlowIntoMoreAndKeepTheirWholeLabels) {
    const float available = kPanelWidth - 16.0f;  // the window's padding, 8 px each side
    std::vector<float> widths;
    for (const auto& name : panel_names()) widths.push_back(tab_width(name));
    const float one_row = std::accumulate(widths.begin(), widths.end(), 0.0f) + 4.0f * static_cast<float>(widths.size() - 1);
    ASSERT_GT(one_row, available) << "the tabs fit one row: this test no longer shows anything";
    const std::vector<int> rows = flow_rows(widths, available, 4.0f);
    ASSERT_EQ(rows.size(), widths.size());
    EXPECT_EQ(rows.front(), 0);
    EXPECT_EQ(rows.back(), 1) << "eight tabs need two rows of the panel";
    std::vector<float> row_width(static_cast<std::size_t>(rows.back() + 1), 0.0f);
    for (std::size_t i = 0; i < rows.size(); ++i) {
        if (i > 0) EXPECT_GE(rows[i], rows[i - 1]) << "tabs keep their order";
        float& w = row_width[static_cast<std::size_t>(rows[i])];
        w += (w > 0 ? 4.0f : 0.0f) + widths[i];
    }
    for (std::size_t r = 0; r < row_width.size(); ++r) EXPECT_LE(row_width[r], available) << "row " << r;
}

TEST(ViewerLayout, AnItemWiderThanARowGetsARowOfItsOwn) {
    EXPECT_EQ(flow_rows({50, 500, 50}, 300, 4), (std::vector<int>{0, 1, 2}));
    EXPECT_EQ(flow_rows({100, 100, 100}, 304, 2), (std::vector<int>{0, 0, 0}));
    EXPECT_EQ(flow_rows({}, 300, 4), std::vector<int>{});
}

TEST(ViewerLayout, FieldsLeaveRoomForTheWidestLabel) {
    const float available = kPanelWidth - 16.0f, widest = 7.0f * 27;  // "scale of visible structures"
    const float w = field_width(available, widest, 4, 80);
    EXPECT_LE(w + 4 + widest, available);
    EXPECT_GT(w, 150) << "the fields themselves stay usable";
    EXPECT_EQ(field_width(200, 190, 4, 80), 80) << "never narrower than the minimum";
}

// ProggyClean: 7 px per character.
float text_width(std::string_view s) { return 7.0f * static_cast<float>(s.size()); }

std::vector<std::string> words_of(const std::string& text) {
    std::istringstream in(text);
    std::vector<std::string> words;
    for (std::string w; in >> w;) words.push_back(w);
    return words;
}

// The status lines and result lines the new-user test saw split ("(opacity scale" / "1.00)",
// "k 1." / "00", "the TF itself: 0." / "0000": Dear ImGui's wrap also breaks after a '.'),
// wrapped at every width from a narrow column to the panel's: each line fits, every word
// (every number) stays whole and in order, and a number stays on the line of the word it
// belongs to wherever the two fit a line.
TEST(ViewerLayout, WrappedTextBreaksAtSpacesOnlyAndKeepsANumberWithItsLabel) {
    const std::vector<std::string> texts = {
        "auto TF done: D_JS 0.3990 -> 0.0430 (opacity scale 1.00)",
        "rules: 3 rules (fitness 0.912) find 1234 voxels; k 1.00 (surroundings 0.25)",
        "highlighted: exported; * keeps the most. D_JS to the visibility of the TF itself; the TF itself: 0.0000",
        "Fig. 3.4's variants (D_JS of what each shows, to the int target):",
        "labelled slices: 12, 19, 25, 31, 40, 41, 42, 43, 44, 45, 46, 47, 48, 49, 50"};
    const std::vector<std::string> together = {"scale 1.00)", "k 1.00", "itself: 0.0000", "D_JS 0.3990", "fitness 0.912)", "find 1234"};
    for (const auto& text : texts) {
        // From the narrowest column that holds the longest word ("(surroundings").
        for (float available = 91; available <= kPanelWidth - 16; available += 7) {
            SCOPED_TRACE(text + " at " + std::to_string(static_cast<int>(available)) + " px");
            const std::vector<std::string> lines = wrap_words(text, available, text_width);
            std::vector<std::string> words;
            for (const auto& line : lines) {
                EXPECT_LE(text_width(line), available) << "\"" << line << "\" is wider than the line";
                EXPECT_FALSE(line.empty());
                for (const auto& w : words_of(line)) words.push_back(w);
            }
            EXPECT_EQ(words, words_of(text)) << "a word was split, lost or moved";
            for (const auto& t : together) {
                if (text.find(t) == std::string::npos || available < 112) continue;  // at 16 characters each fits, "(" included
                EXPECT_TRUE(std::any_of(lines.begin(), lines.end(), [&](const std::string& l) { return l.find(t) != std::string::npos; }))
                    << "\"" << t << "\" is parted over two lines";
            }
        }
    }
}

TEST(ViewerLayout, OnlyAWordWiderThanALineIsBrokenAfterASlashWhereItCanBe) {
    // 10 characters a line.
    EXPECT_EQ(wrap_words("see /a/very/long/path/of/a/volume.nii.gz now", 70, text_width),
              (std::vector<std::string>{"see /a/", "very/long/", "path/of/a/", "volume.nii", ".gz now"}));
    EXPECT_EQ(wrap_words("wrote /tmp/x_vtk.vti, /tmp/x_apply.py", 70, text_width),
              (std::vector<std::string>{"wrote", "/tmp/", "x_vtk.vti,", "/tmp/", "x_apply.py"}));
    EXPECT_EQ(wrap_words("one two\nthree", 300, text_width), (std::vector<std::string>{"one two", "three"}));
    EXPECT_EQ(wrap_words("", 300, text_width), std::vector<std::string>{});
    EXPECT_EQ(wrap_words("a list: 1, 2, 3, 4", 70, text_width), (std::vector<std::string>{"a list: 1,", "2, 3, 4"})) << "a list may break after its commas";
    EXPECT_EQ(wrap_words("abc", 3, text_width), (std::vector<std::string>{"a", "b", "c"})) << "at least a character a line";
}

// A path wider than its field shows its end, which names the file: "...mplates/ch2.nii.gz".
TEST(ViewerLayout, APathTooLongForItsFieldShowsItsEnd) {
    const std::string path = "/usr/share/mricron/templates/ch2.nii.gz";
    EXPECT_EQ(path_tail(path, 400, text_width), path) << "a path that fits is shown whole";
    const std::string shown = path_tail(path, 150, text_width);
    EXPECT_LE(text_width(shown), 150);
    EXPECT_EQ(shown, "...mplates/ch2.nii.gz");
    EXPECT_EQ(path_tail(path, 10, text_width), "...") << "not even the file's last letter fits";
}

TEST(ViewerLayout, TheSegmentedHistogramIsDrawnToFitThePanelNeverShrunk) {
    // auto-tf's colour histogram: 256 intensity bins, 62 px of axis labels and margins.
    const int bins = 256, at_one = 256 + 62, panel = kPanelWidth - 16 - 14;  // less a scrollbar
    const int scale = pixels_per_bin(bins, at_one, panel);
    EXPECT_EQ(scale, 1) << "at 2 pixels a bin it is 574 px wide and shown at 60 %: its labels can't be read";
    EXPECT_LE(at_one + (scale - 1) * bins, panel);
    EXPECT_EQ(pixels_per_bin(bins, at_one, 600), 2) << "a wider panel shows it larger";
    EXPECT_EQ(pixels_per_bin(bins, at_one, 100), 1) << "at least one pixel a bin";
}

// ch2 (181 x 217 x 181 voxels of 1 mm): the coronal slice, x right and z up, shows every row
// from the top of the volume (z = 180) to its bottom (z = 0, the neck, where the scan ends)
// inside the window, at the default size and at 1600 x 1000.
TEST(ViewerLayout, TheCoronalSliceShowsTheWholeVolumeInsideTheWindow) {
    const std::array<std::size_t, 3> dims{181, 217, 181};
    const std::array<double, 3> spacing{1, 1, 1};
    for (const auto& [w, h] : {std::pair{1280, 800}, std::pair{1600, 1000}}) {
        SCOPED_TRACE(std::to_string(w) + " x " + std::to_string(h));
        const Layout l = layout_for(w, h, true);
        ASSERT_TRUE(l.show_slices);
        const Rect& r = l.slices[1];  // axial, coronal, sagittal from the left
        // As the app draws it: the picture inside a 1-pixel frame.
        const auto sw = static_cast<std::uint32_t>(r.width - 2), sh = static_cast<std::uint32_t>(r.height - 2);
        const SliceFit f = slice_fit(dims, spacing, 1, sw, sh);
        EXPECT_EQ(f.u, 0);
        EXPECT_EQ(f.w, 2);
        EXPECT_LE(r.y + 1 + static_cast<int>(f.y0 + f.ph), h) << "the picture's bottom is below the window";
        EXPECT_LE(r.x + 1 + static_cast<int>(f.x0 + f.pw), r.x + r.width);
        EXPECT_EQ(voxel_of_pixel(f, f.pw / 2, 0)[1], 180u) << "the top row is not the volume's top";
        EXPECT_EQ(voxel_of_pixel(f, f.pw / 2, f.ph - 1)[1], 0u) << "the bottom row is not the volume's bottom";
        EXPECT_NEAR(double(f.pw) / f.ph, 1.0, 0.01) << "181 x 181 mm keeps its aspect";
    }
}

}  // namespace
}  // namespace vistf::viewer

namespace vistf::test {
namespace {

// The frame log's list of what the panel could not show whole (a tab's label, a line wider
// than the panel, a field's text, the histogram shrunk), one entry a line.
std::string clipped_of(const nlohmann::json& frames) {
    std::string clipped;
    for (const auto& c : frames["clipped"]) clipped += "\n  " + c.get<std::string>();
    return clipped;
}

// At the default 1280 x 800, every tab, with auto TF's histogram, learned rules and a
// clustering session with a saved structure shown: nothing is cut (tab labels, the status
// line, slider labels, the rules' "=> target", the cluster list under a scrollbar) and the
// histogram is not shrunk.
TEST(ViewerLayout, AtTheDefaultSizeThePanelShowsEveryLabelWhole) {
    VISTF_REQUIRE_XVFB();
    const auto vol = shared_data("sim/neghip.slc");
    VISTF_REQUIRE_SHARED(vol);
    const auto dir = scratch_dir();
    write_rules_phantom(dir);
    const auto log = dir / "frames.json", shot = dir / "rules.png", clusters_shot = dir / "clusters.png", session = dir / "s.json";
    const auto made = run_vistf("--quiet cluster '" + vol.string() + "' -o '" + session.string() + "' --som 16 --clusters 5 --sample 0.2");
    ASSERT_EQ(made.code, 0) << made.err;
    std::string script = "[{\"open\": " + json_str(dir / "p.nhdr") + "}";
    for (const auto& name : viewer::panel_names()) script += ", {\"panel\": \"" + name + "\"}, {\"frames\": 2}";
    script += ", {\"panel\": \"auto-tf\"}, {\"set\": {\"name\": \"iterations\", \"value\": 2}}, {\"run\": \"auto-tf\"}, {\"wait\": \"auto-tf\"}, {\"frames\": 3}"
              ", {\"panel\": \"rules\"}, {\"rules-paint\": {\"slice\": 12, \"at\": [15.5, 15.5], \"radius\": 5.5}}"
              ", {\"rules-paint\": {\"slice\": 19, \"at\": [15.5, 15.5], \"radius\": 5.5}}, {\"rules-learn\": true}, {\"wait\": \"rules\"}"
              ", {\"frames\": 3}, {\"screenshot\": " + json_str(shot) + "}"
              ", {\"open\": " + json_str(session) + "}, {\"panel\": \"clusters\"}, {\"cluster-save\": \"bright\"}, {\"wait\": \"clusters\"}"
              ", {\"frames\": 3}, {\"screenshot\": " + json_str(clusters_shot) + "}]";
    const auto r = run_viewer(dir, script, "--frame-log '" + log.string() + "'");  // no --size: the default
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json frames = nlohmann::json::parse(slurp(log));
    ASSERT_TRUE(frames.contains("clipped")) << "the frame log does not say what was clipped";
    EXPECT_TRUE(frames["clipped"].empty()) << "the panel cut or shrank:" << clipped_of(frames);
}

// At the default size, as the new-user test met them: the file tab with the volume's path in
// its field; the auto-TF tab after "Compare the six targets" (the variants' heading is a
// sentence); the TF tab's editor on a curve (its hints) and, after an export, its Export...
// section open with the loss table and the paths; then a 2-D widget selected (the widgets'
// hint and fields). Nothing is cut.
TEST(ViewerLayout, AtTheDefaultSizeTheComparisonAndTheExportSectionShowEveryLineWhole) {
    VISTF_REQUIRE_XVFB();
    const auto vol = shared_data("sim/neghip.slc");
    VISTF_REQUIRE_SHARED(vol);
    const auto dir = scratch_dir();
    const auto log = dir / "frames.json";
    const auto shot = [&](const char* name) { return ", {\"frames\": 3}, {\"screenshot\": " + json_str(dir / name) + "}"; };
    const std::string script = "[{\"open\": " + json_str(vol) + "}, {\"panel\": \"file\"}" + shot("file.png") +
                               ", {\"panel\": \"auto-tf\"}, {\"set\": {\"name\": \"iterations\", \"value\": 5}}, {\"run\": \"compare\"}, {\"wait\": \"auto-tf\"}" +
                               shot("compare.png") + ", {\"panel\": \"tf\"}" + shot("curve.png") +
                               ", {\"export-tf\": {\"format\": \"vtk\", \"path\": " + json_str(dir / "neghip_tf.vti") + "}}" + shot("export.png") +
                               ", {\"tf-widget\": {\"shape\": \"gaussian\", \"centre\": [0.5, 0.3], \"half_size\": [0.12, 0.25], \"rgba\": [1, 0.6, 0.3, 0.6]}}" +
                               shot("widget.png") + "]";
    const auto r = run_viewer(dir, script, "--frame-log '" + log.string() + "'");  // no --size: the default
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json frames = nlohmann::json::parse(slurp(log));
    ASSERT_TRUE(frames.contains("clipped")) << "the frame log does not say what was clipped";
    EXPECT_TRUE(frames["clipped"].empty()) << "the panel cut or shrank:" << clipped_of(frames);
}

}  // namespace
}  // namespace vistf::test
