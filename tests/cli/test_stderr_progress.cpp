// The CLI's progress lines (ui/cli/stderr_progress.cpp): a stage that takes a second or more
// gets a "done in" line even when it reported nothing in between (one long GPU submission,
// an eigensolve); quick stages and --quiet print nothing.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "ui/cli/stderr_progress.hpp"

using vistf::cli::StderrProgress;

TEST(StderrProgress, ALongStageGetsADoneLineAndAQuickOneNone) {
    testing::internal::CaptureStderr();
    {
        const StderrProgress p(false);
        p.report("quick", 0);
        p.report("quick", 1);
        p.report("long", 0);
        std::this_thread::sleep_for(std::chrono::milliseconds(1100));
        p.report("long", 1);
        p.report("next", 0);
    }
    const std::string err = testing::internal::GetCapturedStderr();
    EXPECT_EQ(err.find("quick"), std::string::npos) << err;
    EXPECT_NE(err.find("long: done in 1."), std::string::npos) << err;
}

TEST(StderrProgress, QuietPrintsNothing) {
    testing::internal::CaptureStderr();
    {
        const StderrProgress p(true);
        p.report("long", 0);
        std::this_thread::sleep_for(std::chrono::milliseconds(1100));
        p.report("long", 1);
    }
    EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

TEST(StderrProgress, AFinishedStageIsNotChargedWithTheWorkAfterIt) {
    // structures read its volume ("decompressing", done) and then rendered for 2 s without a
    // stage of its own: the render was printed as "decompressing ...: done in 2.1 s".
    testing::internal::CaptureStderr();
    {
        const StderrProgress p(false);
        p.report("decompressing", 0);
        p.report("decompressing", 1);
        std::this_thread::sleep_for(std::chrono::milliseconds(1100));  // work that reports nothing
    }
    const std::string err = testing::internal::GetCapturedStderr();
    EXPECT_EQ(err.find("decompressing"), std::string::npos) << err;
}
