#pragma once
// GDCM in a child process (child_process.hpp). Debian's GDCM asserts (and so aborts the
// process) on some malformed files, and a lying length field makes it allocate gigabytes:
// everything GDCM does for vistf (decoding a series, a DICOMDIR's included) runs in a forked
// child whose memory is bounded and whose stderr is captured. A DICOMDIR's index and its
// files' headers are read without GDCM, in-process (dicom_elements.hpp, dicomdir.hpp).
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/io/child_process.hpp"
#include "engine/util/progress.hpp"

namespace vistf::io {

/// The memory decoding `files` may take: child_memory_budget of their total size (room for
/// the slices and the assembled volume of a strongly compressed series, never more than
/// twice the volume limit).
std::uint64_t decode_budget(const std::vector<std::string>& files);

/// run_in_child with GDCM's warnings off in the child, its messages naming "the DICOM
/// decoder (GDCM)" and `name`; `decoder_log` receives what GDCM printed, when set. `body`
/// reports to the Progress it is given (the child's), never to `progress`.
void run_in_gdcm_child(const std::string& name, std::uint64_t budget, const Progress& progress,
                       const std::function<void(std::string_view)>& decoder_log, const ChildBody& body,
                       const std::function<void(int in_fd)>& receive);

}  // namespace vistf::io
