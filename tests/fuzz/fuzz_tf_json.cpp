// The JSON TF files of other tools: Slicer's .vp.json, ParaView presets and niivue colormaps.
// Each reader gets every input; whatever parses must be written and read back.
#include "engine/tf/interop/niivue_colormap.hpp"
#include "engine/tf/interop/paraview_preset.hpp"
#include "engine/tf/interop/slicer_files.hpp"
#include "tests/fuzz/fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text = vistf::io::as_text(fuzz::bytes(data, size));
    fuzz::run([&] {
        const auto s = vistf::parse_slicer_vp_json(text, "fuzz-input");
        fuzz::must_succeed([&] { vistf::parse_slicer_vp_json(vistf::write_slicer_vp_json(s), "fuzz-written"); });
    });
    fuzz::run([&] {
        for (const auto& s : vistf::parse_paraview_presets(text, "fuzz-input"))
            fuzz::must_succeed([&] { vistf::parse_paraview_presets(vistf::write_paraview_preset(s), "fuzz-written"); });
    });
    return fuzz::run([&] {
        const auto c = vistf::parse_niivue_colormap(text, "fuzz-input");
        fuzz::must_succeed([&] { vistf::parse_niivue_colormap(vistf::write_niivue_colormap(c), "fuzz-written"); });
        if (c.min && c.max) vistf::niivue_to_separable(c, "fuzz-input");
    });
}
