// EyeLink ASC and CSV fixation lists: every real recording in ../shared/attention/eyelink
// parses with the right fixation counts per eye and trial (counted independently from the
// EFIX lines of each START/END block), a hand-written fixture covers the warnings, and
// every malformed file in tests/corpus/gaze/bad fails with a message naming file and line.
#include <gtest/gtest.h>

#include <map>

#include "compute/attention/fixation_selection.hpp"
#include "engine/io/eyelink_asc.hpp"
#include "engine/io/fixation_csv.hpp"
#include "engine/io/gaze_file.hpp"
#include "engine/util/errors.hpp"
#include "tests/support/paths.hpp"

using namespace vistf;

namespace {

struct Recording {
    const char* file;
    std::vector<std::pair<int, int>> per_trial;  ///< (left, right) EFIX count of each trial
    std::vector<std::string> trial_ids;           ///< first ids
};

void PrintTo(const Recording& r, std::ostream* os) { *os << r.file; }

class EyelinkFile : public ::testing::TestWithParam<Recording> {};

}  // namespace

TEST_P(EyelinkFile, ParsesWithTheRightCountsPerEyeAndTrial) {
    const Recording& r = GetParam();
    const auto path = test::shared_attention(std::string("eyelink/") + r.file);
    VISTF_REQUIRE_SHARED(path);
    const io::GazeRecording rec = io::read_eyelink_asc(path);
    EXPECT_EQ(rec.screen_width, 1024);
    EXPECT_EQ(rec.screen_height, 768);
    ASSERT_EQ(rec.trials.size(), r.per_trial.size());
    std::vector<std::pair<int, int>> got(rec.trials.size());
    for (const auto& f : rec.fixations) (f.eye == 'L' ? got[static_cast<std::size_t>(f.trial)].first : got[static_cast<std::size_t>(f.trial)].second)++;
    EXPECT_EQ(got, r.per_trial);
    for (std::size_t i = 0; i < r.trial_ids.size(); ++i) EXPECT_EQ(rec.trials[i].id, r.trial_ids[i]);
    EXPECT_TRUE(rec.warnings.empty()) << rec.warnings.front();
    for (const auto& f : rec.fixations) {
        EXPECT_GT(f.duration_ms, 0);
        EXPECT_GE(f.x, 0);
        EXPECT_LT(f.x, 1024);
    }
}

INSTANTIATE_TEST_SUITE_P(
    Shared, EyelinkFile,
    ::testing::Values(Recording{"mono250.asc.gz", {{2, 0}, {2, 0}, {2, 0}, {3, 0}}, {"0", "1", "2", "3"}},
                      Recording{"mono500.asc.gz", {{4, 0}, {4, 0}, {2, 0}, {2, 0}}, {"0", "1"}},
                      Recording{"mono1000.asc.gz", {{0, 3}, {0, 2}, {0, 3}, {0, 2}}, {"0"}},
                      Recording{"bino250.asc.gz", {{2, 2}, {3, 3}, {2, 2}, {2, 2}}, {"0", "1"}},
                      Recording{"monoRemote250.asc.gz", {{1, 0}, {1, 0}, {1, 0}, {1, 0}}, {"0"}},
                      Recording{"data1.asc.gz",
                                {{0, 7}, {0, 3}, {0, 4}, {0, 3}, {0, 3}, {0, 4}, {0, 4}, {0, 3}, {0, 5}, {0, 2},
                                 {0, 4}, {0, 5}, {0, 4}, {0, 3}, {0, 4}, {0, 4}, {0, 4}, {0, 5}, {0, 2}, {0, 3}},
                                {"1", "2", "3"}}),
    [](const auto& param_info) {
        std::string n = param_info.param.file;
        return n.substr(0, n.find('.'));
    });

TEST(EyelinkAsc, StimulusMessagesNameTheTrials) {
    const auto path = test::shared_attention("eyelink/data1.asc.gz");
    VISTF_REQUIRE_SHARED(path);
    io::AscOptions opt;
    opt.stimulus_msg = "start_trial %s";
    const auto rec = io::read_eyelink_asc(path, opt);
    ASSERT_EQ(rec.trials.size(), 20u);
    for (std::size_t i = 0; i < rec.trials.size(); ++i) EXPECT_EQ(rec.trials[i].stimulus, std::to_string(i)) << i;
    EXPECT_EQ(rec.trials[0].subject, "data1");
}

TEST(EyelinkAsc, BinocularDominantEyeAndBothEyes) {
    const auto path = test::shared_attention("eyelink/bino250.asc.gz");
    VISTF_REQUIRE_SHARED(path);
    const auto rec = io::read_eyelink_asc(path);
    attention::SelectionOptions opt;
    opt.eye = attention::EyeChoice::both;
    const auto both = attention::select_fixations({rec}, 1024, 768, opt);
    EXPECT_EQ(both.total.read, 18u);
    EXPECT_EQ(both.total.used + (both.dropped_by_reason.count("outside_stimulus") ? both.dropped_by_reason.at("outside_stimulus") : 0u), 18u);
    opt.eye = attention::EyeChoice::dominant;
    const auto dom = attention::select_fixations({rec}, 1024, 768, opt);
    EXPECT_EQ(dom.dropped_by_reason.at("other_eye"), 9u);
    // The dominant eye is the one with more fixation time.
    double dur[2] = {0, 0};
    for (const auto& f : rec.fixations) dur[f.eye == 'L' ? 0 : 1] += f.duration_ms;
    const std::string expected = dur[0] > dur[1] ? "L" : "R";
    EXPECT_EQ(dom.per_eye.at(expected).used + dom.per_eye.at(expected).dropped, 9u);
    EXPECT_EQ(dom.per_eye.at(expected == "L" ? "R" : "L").used, 0u);
}

TEST(EyelinkAsc, FixtureWarningsPlacementAndDrops) {
    io::AscOptions opt;
    opt.stimulus_msg = "IMAGE %s";
    const auto rec = io::read_eyelink_asc(test::corpus("gaze/good/tiny.asc"), opt);
    EXPECT_EQ(rec.screen_width, 800);
    EXPECT_EQ(rec.screen_height, 600);
    ASSERT_EQ(rec.trials.size(), 2u);
    EXPECT_EQ(rec.trials[0].id, "T1");
    EXPECT_EQ(rec.trials[0].stimulus, "stim/a.png");
    EXPECT_EQ(rec.trials[1].stimulus, "stim/b.png");
    EXPECT_EQ(rec.fixations.size(), 4u);
    // Unknown event, fixation without a position, missing END: three counted warnings.
    ASSERT_EQ(rec.warnings.size(), 3u);
    EXPECT_NE(rec.warnings[0].find("line 12: unknown event type \"FOO\""), std::string::npos) << rec.warnings[0];
    EXPECT_NE(rec.warnings[1].find("line 13: fixation without a position"), std::string::npos) << rec.warnings[1];
    EXPECT_NE(rec.warnings[2].find("has no END"), std::string::npos) << rec.warnings[2];

    // A 400 x 300 stimulus centred on the 800 x 600 screen: offset (200, 150).
    attention::SelectionOptions sel;
    sel.stimulus = "a.png";
    const auto a = attention::select_fixations({rec}, 400, 300, sel);
    EXPECT_EQ(a.total.read, 4u);
    EXPECT_EQ(a.total.used, 1u);
    EXPECT_EQ(a.dropped_by_reason.at("outside_stimulus"), 1u);
    EXPECT_EQ(a.dropped_by_reason.at("other_stimulus"), 2u);
    ASSERT_EQ(a.points.size(), 1u);
    EXPECT_EQ(a.points[0].x, 200);
    EXPECT_EQ(a.points[0].y, 150);
    // Explicit placement and scale: stimulus pixel = (screen - offset) / scale.
    sel.stimulus = "b.png";
    sel.placement.offset_x = 0;
    sel.placement.offset_y = 0;
    sel.placement.scale = 2;
    const auto b = attention::select_fixations({rec}, 400, 300, sel);
    ASSERT_EQ(b.points.size(), 1u);  // (799.4, 599.4) / 2 rounds to (400, 300): outside
    EXPECT_EQ(b.points[0].x, 5);
    EXPECT_EQ(b.points[0].y, 5);
}

TEST(FixationCsv, OneBasedPositionsAndTrialsPerImageAndSubject) {
    const auto rec = io::read_fixation_csv(test::corpus("gaze/good/tiny.csv"));
    EXPECT_EQ(rec.trials.size(), 3u);
    EXPECT_EQ(rec.fixations.size(), 4u);
    attention::SelectionOptions opt;
    opt.stimulus = "a.png";
    const auto sel = attention::select_fixations({rec}, 50, 40, opt);
    ASSERT_EQ(sel.points.size(), 3u);
    EXPECT_EQ(sel.points[0].x, 0);  // (1, 1) is the top-left pixel
    EXPECT_EQ(sel.points[0].y, 0);
    EXPECT_EQ(sel.points[1].x, 39);  // round(40.4) - 1
    EXPECT_EQ(sel.points[1].y, 30);  // round(30.6) - 1
    EXPECT_EQ(sel.participants.size(), 2u);
    EXPECT_EQ(sel.points[2].duration_ms, 150);
}

TEST(GazeFiles, MalformedFilesFailWithFileAndLine) {
    const std::map<std::string, std::string> expected = {
        {"asc_non_numeric.asc", "line 3: EFIX duration \"ten\" is not a number"},
        {"asc_bad_eye.asc", "line 2: EFIX eye \"X\" is not L or R"},
        {"asc_short_efix.asc", "line 2: EFIX needs eye"},
        {"asc_not_asc.asc", "line 1: \"Dear\" is neither an ASC keyword"},
        {"asc_binary.asc", "not an EyeLink ASC file"},
        {"asc_absurd_screen.asc", "is absurd"},
        {"asc_backwards_time.asc", "line 2: EFIX ends before it starts"},
        {"csv_no_header.csv", "line 1: header has no \"image\" column"},
        {"csv_nan.csv", "line 2: x \"nan\" is not a finite number"},
        {"csv_field_count.csv", "line 2: 3 fields, the header has 4"},
        {"csv_negative_duration.csv", "line 2: negative fixation duration"},
        {"csv_empty.csv", "empty fixation list"},
        {"csv_duplicate_column.csv", "line 1: header names column \"subject\" twice"},
        {"csv_unknown_header.csv", "header has no \"image\" column (expected image,subject,x,y"},
    };
    int checked = 0;
    for (const auto& entry : std::filesystem::directory_iterator(test::corpus("gaze/bad"))) {
        const std::string file = entry.path().filename().string();
        ASSERT_TRUE(expected.count(file)) << file << " has no expected message here";
        try {
            // As the commands read them: by name and content (read_gaze_file).
            io::read_gaze_file(entry.path(), {}, false);
            ADD_FAILURE() << file << ": parsed without error";
        } catch (const InputError& e) {
            const std::string what = e.what();
            EXPECT_NE(what.find(file), std::string::npos) << what;
            EXPECT_NE(what.find(expected.at(file)), std::string::npos) << what;
        }
        ++checked;
    }
    EXPECT_EQ(checked, static_cast<int>(expected.size()));
}
