#pragma once
// Shared by the fuzz targets: a parser may only succeed or throw InputError. Any other
// exception escapes LLVMFuzzerTestOneInput and libFuzzer reports it as a crash, as it does
// for sanitizer findings. Volumes are capped at 64 MiB so a header cannot OOM the fuzzer.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <span>

#include "engine/io/payload.hpp"
#include "engine/io/readers.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/progress.hpp"

namespace fuzz {

inline vistf::io::ByteView bytes(const std::uint8_t* data, std::size_t size) {
    return {reinterpret_cast<const std::byte*>(data), size};
}

/// Detached data files resolve to a small fixed payload (or, for odd names, to an error),
/// so the detached-file code paths are exercised without touching the file system.
inline vistf::io::Bytes fake_data_file(const std::string& name) {
    if (name.size() % 3 == 0) throw vistf::InputError(name + ": cannot open (fuzz)");
    vistf::io::Bytes b(96);
    for (std::size_t i = 0; i < b.size(); ++i) b[i] = static_cast<std::byte>(i * 7);
    return b;
}

/// For what must not fail once the input parsed (reading back what was written from it):
/// an InputError there is a bug, reported to libFuzzer as a crash.
template <class F>
void must_succeed(F&& f) {
    try {
        f();
    } catch (const vistf::InputError& e) {
        std::fprintf(stderr, "what was written from a parsed input does not parse: %s\n", e.what());
        __builtin_trap();
    }
}

template <class F>
int run(F&& parse) {
    try {
        parse();
    } catch (const vistf::InputError&) {
    }
    return 0;
}

}  // namespace fuzz

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    vistf::io::set_max_volume_bytes(64u << 20);
    return 0;
}
