// The 2-D map parsers (.npy and CSV) used by `vistf ncut`.
#include "engine/io/map_io.hpp"
#include "tests/fuzz/fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return fuzz::run([&] {
        if (size > 0 && data[0] == 0x93) vistf::io::parse_npy(fuzz::bytes(data, size), "fuzz-input.npy");
        else vistf::io::parse_csv_map(vistf::io::as_text(fuzz::bytes(data, size)), "fuzz-input.csv");
    });
}
