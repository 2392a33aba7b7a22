// The clustering session parser of `vistf structures` (SESSION.json and its two binary
// sidecars). One input holds all three, separated by a line "--8<--".
#include <string_view>

#include "compute/cluster/session.hpp"
#include "tests/fuzz/fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view all(reinterpret_cast<const char*>(data), size), cut("\n--8<--\n");
    const std::size_t a = all.find(cut), b = a == std::string_view::npos ? a : all.find(cut, a + cut.size());
    if (b == std::string_view::npos) return 0;
    auto bytes_of = [](std::string_view v) {
        const auto* p = reinterpret_cast<const std::byte*>(v.data());
        return vistf::io::Bytes(p, p + v.size());
    };
    const std::string json(all.substr(0, a));
    const auto som = bytes_of(all.substr(a + cut.size(), b - a - cut.size())), ids = bytes_of(all.substr(b + cut.size()));
    return fuzz::run([&] { vistf::parse_session(json, som, ids, "fuzz-session.json"); });
}
