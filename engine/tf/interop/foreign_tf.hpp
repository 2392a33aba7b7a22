#pragma once
// Transfer functions of other tools, wherever --tf takes a file: a 3D Slicer .vp or
// .vp.json, a preset of a Slicer presets.xml (FILE.xml:NAME), a ParaView preset
// (FILE.json[:NAME]) or a niivue colormap (.json). Each becomes a vistf TF by
// sample_separable: in the file's own units, opacity per the file's unit distance.
// The functions read are kept in provenance["imported"], so that exporting an unedited
// import writes the same numbers again.
#include <optional>
#include <string>

#include "engine/tf/interop/separable_tf.hpp"
#include "engine/tf/transfer_function.hpp"

namespace vistf {

/// What a --tf argument names when it is another tool's file; nullopt when it names no
/// such file (a vistf TF file, a preset name or nothing). Throws InputError (exit 3) naming
/// the file and the line or field for a foreign file that is malformed, or a preset name
/// it does not hold (listing those it does).
std::optional<TransferFunction> load_foreign_tf(const std::string& argument);

/// The functions an imported TF was sampled from, while its table is still theirs (an edit
/// in the viewer, or a resampling, makes it a vistf TF again); `spacing` is the volume's,
/// for a TF whose gradient axis was converted to mm (gradient_in_mm).
std::optional<SeparableTf> imported_functions(const TransferFunction& tf, const std::array<double, 3>& spacing = {1, 1, 1});

}  // namespace vistf
