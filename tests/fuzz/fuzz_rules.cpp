// The rule-template parser of `vistf rules apply --rules RULES.json`.
#include <string_view>

#include "compute/rules/rule_template.hpp"
#include "tests/fuzz/fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    return fuzz::run([&] { vistf::parse_rule_template_text(text, "fuzz-rules.json"); });
}
