#include "engine/io/gdcm_child.hpp"

#include <filesystem>

#include <gdcmTrace.h>

namespace vistf::io {

std::uint64_t decode_budget(const std::vector<std::string>& files) {
    // A lying length field in a 100-byte file made GDCM allocate and touch 4 GiB (a libFuzzer
    // find); under this limit the allocation fails and the file is reported instead.
    std::uint64_t input = 0;
    for (const auto& f : files) {
        std::error_code ec;
        const auto size = std::filesystem::file_size(f, ec);
        if (!ec) input += size;
    }
    return child_memory_budget(input);
}

void run_in_gdcm_child(const std::string& name, std::uint64_t budget, const Progress& progress,
                       const std::function<void(std::string_view)>& decoder_log, const ChildBody& body,
                       const std::function<void(int in_fd)>& receive) {
    const ChildTask task{.name = name,
                         .budget = budget,
                         .library = "the DICOM decoder (GDCM)",
                         .after_crash = "; a file in it is malformed",
                         .failed = "reading the DICOM series failed",
                         .work = "decoding",
                         .oom_cause = "a length field in a file is probably wrong",
                         .stage = "reading DICOM " + name,
                         .setup = [] {
                             gdcm::Trace::WarningOff();  // vistf reports what matters as one message
                             gdcm::Trace::DebugOff();
                         }};
    run_in_child(task, progress, decoder_log, body, receive);
}

}  // namespace vistf::io
