// Slicer's .vp text: parse; whatever parses must be written and read back, and sampled into
// a TF of bounded size.
#include "engine/tf/interop/slicer_files.hpp"
#include "tests/fuzz/fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return fuzz::run([&] {
        const auto s = vistf::parse_slicer_vp(vistf::io::as_text(fuzz::bytes(data, size)), "fuzz-input");
        fuzz::must_succeed([&] { vistf::parse_slicer_vp(vistf::write_slicer_vp(s), "fuzz-written"); });
        if (vistf::sample_separable(s).bin_count() > (std::size_t{1} << 20)) __builtin_trap();
    });
}
