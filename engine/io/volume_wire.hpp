#pragma once
// A Volume over a file descriptor, from a decoder's child process (child_process.hpp) to
// vistf: one format for every reader that decodes in a child (DICOM through GDCM, MINC 2
// through HDF5). Native byte order: the same machine reads what it wrote.
//
// The parent trusts nothing it reads: a child whose library was subverted by a malformed file
// can write anything. receive_volume checks every field against the Volume's contract before
// it allocates or returns, and each failure is an InputError "<name>: the decoder's result ...".
#include <cstddef>
#include <cstdint>
#include <string>

#include "engine/volume/volume.hpp"

namespace vistf::io {

/// At most this many warnings, each of at most kMaxWireWarningBytes, cross the wire; the
/// format and modality at most kMaxWireNameBytes each.
inline constexpr std::size_t kMaxWireWarnings = 1000;
inline constexpr std::size_t kMaxWireWarningBytes = 16u << 10;
inline constexpr std::size_t kMaxWireNameBytes = 256;

/// Writes every field a reader sets (dims, spacing, type, patient_axes, origin, frame,
/// frames, modality, format, warnings, data; not source, which the parent sets) to `fd`.
/// For the child's side: a failed write ends the process (write_all). Warnings beyond the
/// bounds above are cut to them, so that an honest child is never refused.
void send_volume(int fd, const Volume& v);

/// Reads what send_volume wrote, from fd's current position to its end, and checks it: a
/// known scalar type; dims each >= 1 whose voxels fit in max_volume_bytes()
/// (checked_payload_bytes); exactly dims x scalar size bytes of data and nothing after them;
/// finite, positive spacing; finite patient axes and origin, the origin only with axes;
/// frames >= 1, 0 <= frame < frames and frame == `frame` (the one asked for); at most
/// kMaxWireWarnings warnings, and each string within its bound. Sets source to `name`.
/// Throws InputError "<name>: the decoder's result ..." on the first field that fails.
Volume receive_volume(int fd, const std::string& name, std::int64_t frame);

}  // namespace vistf::io
