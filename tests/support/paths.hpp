#pragma once
// Where test inputs live: the checked-in corpus, the shared real data beside the repo
// (../shared, present in CI, skipped with a message when absent), and a scratch folder.
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace vistf::test {

// VISTF_SOURCE_DIR and VISTF_SHARED in the environment move them, for test binaries run on
// another machine than the one that built them (bench/device_check.sh).
inline std::filesystem::path source_dir() {
    const char* moved = std::getenv("VISTF_SOURCE_DIR");
    return moved && *moved ? moved : VISTF_SOURCE_DIR;
}
inline std::filesystem::path corpus(const std::string& rel) { return source_dir() / "tests" / "corpus" / rel; }
inline std::filesystem::path shared_root() {
    const char* moved = std::getenv("VISTF_SHARED");
    return moved && *moved ? std::filesystem::path(moved) : source_dir().parent_path() / "shared";
}
inline std::filesystem::path shared_data(const std::string& rel) { return shared_root() / "data" / rel; }

/// A fresh, empty folder for this test's outputs.
inline std::filesystem::path scratch_dir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const auto dir = std::filesystem::temp_directory_path() / "vistf-tests" / (std::string(info->test_suite_name()) + "." + info->name());
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

}  // namespace vistf::test

namespace vistf::test {
/// True in CI (CI=true), where ../shared is always present: a missing file there is a failure.
inline bool shared_data_required() {
    const char* ci = std::getenv("CI");
    return ci && std::string(ci) == "true";
}
}  // namespace vistf::test

/// Skips the current test with `skip` when `present` is false; fails it with `missing` in CI,
/// which provides everything (../shared, the packages the set-up installs).
#define VISTF_REQUIRE_PRESENT(present, missing, skip)                                  \
    do {                                                                               \
        if (!(present)) {                                                              \
            if (vistf::test::shared_data_required()) FAIL() << missing;                \
            GTEST_SKIP() << skip;                                                      \
        }                                                                              \
    } while (0)

/// Skips the current test (with the reason) when a shared-data path is missing; fails it in CI.
#define VISTF_REQUIRE_SHARED(path)                                                                   \
    VISTF_REQUIRE_PRESENT(std::filesystem::exists(path), (path).string() << " is missing, and CI provides ../shared", \
                          "skipped: " << (path).string() << " is not present (../shared/data is provided in CI; see its README)")

namespace vistf::test {
inline std::filesystem::path shared_attention(const std::string& rel) { return shared_root() / "attention" / rel; }
/// A file of the OSIE eye-tracking set in ../shared/attention/osie.
inline std::filesystem::path osie(const std::string& file) { return shared_attention("osie/" + file); }
}  // namespace vistf::test

namespace vistf::test {
/// A real file of another tool (3D Slicer, niivue) in ../shared/interop.
inline std::filesystem::path shared_interop(const std::string& file) { return shared_root() / "interop" / file; }
}  // namespace vistf::test
