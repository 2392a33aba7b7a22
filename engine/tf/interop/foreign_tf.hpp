#pragma once
// Transfer functions of other tools, wherever --tf takes a file: a 3D Slicer .vp or
// .vp.json, a preset of a Slicer presets.xml (FILE.xml:NAME), a ParaView preset
// (FILE.json[:NAME]) or a niivue colormap (.json). Each becomes a vistf TF by
// sample_separable: in the file's own units, opacity per the file's unit distance.
// The functions read are kept in provenance["imported"], so that exporting an unedited
// import writes the same numbers again.
#include <optional>
#include <string>
#include <vector>

#include "engine/tf/interop/separable_tf.hpp"
#include "engine/tf/transfer_function.hpp"

namespace vistf {

/// What a --tf argument names when it is another tool's file; nullopt when it names no
/// such file (a vistf TF file, a preset name or nothing). Throws InputError (exit 3) naming
/// the file and the line or field for a foreign file that is malformed, or a preset name
/// it does not hold (listing those it does).
std::optional<TransferFunction> load_foreign_tf(const std::string& argument);
/// `tf import`: load_foreign_tf where the argument must name another tool's file; throws
/// InputError naming the file when it is not there or is no such file.
TransferFunction import_foreign_tf(const std::string& argument);

struct ImportedFunctions {
    std::string format;  ///< "slicer-vp", "slicer-json", "slicer-presets", "paraview", "niivue"
    SeparableTf functions;
};
/// The functions an imported TF was sampled from, while its table is still theirs (an edit
/// in the viewer, or a resampling, makes it a vistf TF again; so does provenance that does
/// not read as an import). `spacing` is the volume's, for a TF whose gradient axis was
/// converted to mm (gradient_in_mm).
std::optional<ImportedFunctions> imported_functions(const TransferFunction& tf, const std::array<double, 3>& spacing = {1, 1, 1});

/// The presets a Slicer presets.xml or a ParaView preset file holds, in file order, each with
/// whether it can be a TF (a ParaView colour map without opacity cannot). Throws InputError
/// naming the file when it is neither.
struct ForeignPreset {
    std::string name;
    bool usable = true;
};
std::vector<ForeignPreset> foreign_presets(const std::string& file);

/// The file a --tf argument reads: FILE for FILE:NAME, else the argument itself (so that
/// an output is never written over the file a preset was read from).
std::string tf_argument_file(const std::string& argument);

}  // namespace vistf
