// The overview's importance weights (`vistf cluster --overview ... --importance FILE`).
#include <cmath>
#include <string_view>

#include "compute/cluster/importance_file.hpp"
#include "tests/fuzz/fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    return fuzz::run([&] {
        const auto w = vistf::parse_importance_weights(text, "fuzz.importance");
        if (w.empty()) __builtin_trap();  // an empty array is refused, never returned
        for (const double v : w)
            if (!std::isfinite(v) || v < 0) __builtin_trap();  // nor a weight the target cannot take
    });
}
