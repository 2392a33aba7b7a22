// MINC 2: HDF5, read by the HDF5 library in a forked child (minc2_reader.cpp). libFuzzer
// sees coverage of the parent's side only (the child's counters die with it), and a crash
// inside HDF5 must be bad input, not a crash of ours. Slow: a fork of an ASan process each.

#include "tests/fuzz/fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::int64_t frame = size % 3 == 0 ? 1 : 0;  // the second volume, for a third of the inputs
    return fuzz::run([&] {
        try {
            vistf::io::read_minc2(fuzz::bytes(data, size), "fuzz-input.mnc", frame);
        } catch (const vistf::InvalidParameter& e) {
            if (e.name() != "frame") throw;
        }
    });
}
