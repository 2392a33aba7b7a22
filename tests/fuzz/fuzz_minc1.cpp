// MINC 1: netCDF classic, parsed by vistf (minc1_reader.cpp), then scaled and oriented as
// every MINC file (minc_reader.cpp). Seeds: the .mnc fixtures (MINC 2 ones are refused at once).
#include "tests/fuzz/fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::int64_t frame = size % 3 == 0 ? 1 : 0;  // the second volume, for a third of the inputs
    return fuzz::run([&] {
        try {
            vistf::io::read_minc1(fuzz::bytes(data, size), "fuzz-input.mnc", frame);
        } catch (const vistf::InvalidParameter& e) {
            if (e.name() != "frame") throw;
        }
    });
}
