// The input is a PAR header; its REC is fuzz_common's fixed 96-byte payload (the fixture's
// 4 x 3 x 2 x 2 16-bit voxels fit), or a load error for some names.
#include "tests/fuzz/fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    // Odd sizes ask for the second volume: InvalidParameter "frame" where there is one.
    return fuzz::run([&] {
        try {
            vistf::io::read_parrec(fuzz::bytes(data, size), "fuzz-input.PAR", fuzz::fake_data_file, vistf::Progress::none(), size % 2);
        } catch (const vistf::InvalidParameter& e) {
            if (e.name() != "frame") throw;
        }
    });
}
