// Slicer's presets.xml (and MRML scenes): parse; whatever parses must be written and read back.
#include "engine/tf/interop/slicer_files.hpp"
#include "tests/fuzz/fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return fuzz::run([&] {
        std::string again = "<MRML>\n";
        const auto presets = vistf::parse_slicer_presets(vistf::io::as_text(fuzz::bytes(data, size)), "fuzz-input");
        for (const auto& s : presets) again += vistf::write_slicer_preset_element(s);
        fuzz::must_succeed([&] {
            if (vistf::parse_slicer_presets(again + "</MRML>\n", "fuzz-written").size() != presets.size()) __builtin_trap();
        });
    });
}
