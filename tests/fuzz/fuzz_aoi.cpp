// The AOI file parser of `vistf attention aoi|rank` (JSON: circles, polygons, masks).
// Masks resolve to a small fixed map, or to an error for odd names, as the volume
// fuzzers do with detached data files.
#include "compute/attention/aoi.hpp"
#include "tests/fuzz/fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    return fuzz::run([&] {
        const auto aois = vistf::attention::parse_aois(text, "fuzz-input.json", "/nonexistent", [](const std::filesystem::path& p) {
            if (p.string().size() % 3 == 0) throw vistf::InputError(p.string() + ": cannot open (fuzz)");
            return vistf::attention::Map(16, 12, 1.0);
        });
        for (const auto& a : aois) vistf::attention::rasterize(a, 16, 12);
    });
}
