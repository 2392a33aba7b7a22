// DICOM goes through GDCM, which reads files: each input is written to a private temp file
// and read as a one-file series.
#include <cstdio>
#include <filesystem>
#include <unistd.h>

#include "tests/fuzz/fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::filesystem::path file =
        std::filesystem::temp_directory_path() / ("vistf-fuzz-dicom-" + std::to_string(::getpid()) + ".dcm");
    if (FILE* f = std::fopen(file.c_str(), "wb")) {
        std::fwrite(data, 1, size, f);
        std::fclose(f);
    }
    return fuzz::run([&] { vistf::io::read_dicom(file); });
}
