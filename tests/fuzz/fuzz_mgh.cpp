#include "tests/fuzz/fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return fuzz::run([&] { vistf::io::read_mgh(fuzz::bytes(data, size), "fuzz-input"); });
}
