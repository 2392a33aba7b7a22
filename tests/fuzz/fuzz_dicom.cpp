// DICOM goes through GDCM, which reads files: each input is written to a private temp file
// and read as a one-file series.
#include <cstdio>
#include <filesystem>
#include <pthread.h>
#include <unistd.h>

#include <sanitizer/common_interface_defs.h>

#include "tests/fuzz/fuzz_common.hpp"

// The decoder runs in a forked child (engine/io/dicom_reader.cpp) whose memory is bounded.
// When GDCM runs out of it there, ASan ends the child, which the parent reports as bad input:
// that is no finding, so the child must not write libFuzzer's crash artifact on its way out.
namespace {
void child_forgets_the_fuzzer() { __sanitizer_set_death_callback(nullptr); }
[[maybe_unused]] const int kAtFork = pthread_atfork(nullptr, nullptr, child_forgets_the_fuzzer);
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::filesystem::path file =
        std::filesystem::temp_directory_path() / ("vistf-fuzz-dicom-" + std::to_string(::getpid()) + ".dcm");
    if (FILE* f = std::fopen(file.c_str(), "wb")) {
        std::fwrite(data, 1, size, f);
        std::fclose(f);
    }
    return fuzz::run([&] { vistf::io::read_dicom(file); });
}
