// A DICOMDIR names files beside it: each input is written as DICOMDIR into a private folder
// that also holds the corpus disc's series (tests/corpus/good/dicomdir: ser1/, ser2/), so that
// the records the seeds name resolve. The index is listed in-process (dicom_elements.hpp: the
// element walk; dicomdir_tree.hpp: the records' tree; dicomdir_files.hpp: the files' headers),
// and each series it lists (the first two) is opened, which GDCM decodes in a forked child.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <pthread.h>
#include <unistd.h>

#include <sanitizer/common_interface_defs.h>

#include "engine/io/dicomdir.hpp"
#include "tests/fuzz/fuzz_common.hpp"

// As in fuzz_dicom.cpp: GDCM runs in forked children whose memory is bounded; a child that
// ASan ends is reported by the parent as bad input, and must not write a crash artifact.
namespace {
void child_forgets_the_fuzzer() { __sanitizer_set_death_callback(nullptr); }
[[maybe_unused]] const int kAtFork = pthread_atfork(nullptr, nullptr, child_forgets_the_fuzzer);

// The private folder, removed when the fuzzer exits (by the process that made it: the forked
// children end with _exit, but a stray exit() there must not remove it under the parent).
std::filesystem::path g_disc;
pid_t g_disc_owner = 0;
void remove_disc() {
    std::error_code ec;
    if (::getpid() == g_disc_owner) std::filesystem::remove_all(g_disc, ec);
}

std::filesystem::path disc() {
    const auto dir = std::filesystem::temp_directory_path() / ("vistf-fuzz-dicomdir-" + std::to_string(::getpid()));
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    g_disc = dir;
    g_disc_owner = ::getpid();
    std::atexit(remove_disc);
    for (const char* series : {"ser1", "ser2"})
        std::filesystem::copy(std::filesystem::path(VISTF_CORPUS) / "good/dicomdir" / series, dir / series,
                              std::filesystem::copy_options::recursive | std::filesystem::copy_options::skip_existing, ec);
    return dir;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::filesystem::path file = disc() / "DICOMDIR";
    (void)vistf::io::is_dicomdir(fuzz::bytes(data, size));  // the format check, on the bytes alone
    if (FILE* f = std::fopen(file.c_str(), "wb")) {
        std::fwrite(data, 1, size, f);
        std::fclose(f);
    }
    return fuzz::run([&] {
        const auto listing = vistf::io::list_dicomdir(file);
        for (std::size_t i = 0; i < listing.series.size() && i < 2; ++i) {
            (void)vistf::io::describe_series(listing.series[i]);
            try {
                vistf::io::read_dicomdir_series(file, std::to_string(i + 1));
            } catch (const vistf::InputError&) {
            }
        }
    });
}
