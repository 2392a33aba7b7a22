#include "tests/fuzz/fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    // The last byte's low bit names the input a .hdr, so that Analyze 7.5 (a .hdr without
    // NIfTI magic) is reached too; the fake loader supplies its .img.
    const bool hdr = size > 0 && (data[size - 1] & 1);
    return fuzz::run([&] { vistf::io::read_nifti(fuzz::bytes(data, size), hdr ? "fuzz-input.hdr" : "fuzz-input", fuzz::fake_data_file); });
}
