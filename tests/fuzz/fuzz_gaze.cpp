// The eye-tracking parsers used by `vistf attention`: EyeLink ASC and CSV fixation lists.
// Every input goes through both (a file is either, and neither may crash on the other).
#include "engine/io/eyelink_asc.hpp"
#include "engine/io/fixation_csv.hpp"
#include "tests/fuzz/fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto text = vistf::io::as_text(fuzz::bytes(data, size));
    vistf::io::AscOptions opt;
    opt.stimulus_msg = "IMAGE %s";
    fuzz::run([&] { vistf::io::parse_eyelink_asc(text, "fuzz-input.asc", opt); });
    return fuzz::run([&] { vistf::io::parse_fixation_csv(text, "fuzz-input.csv"); });
}
