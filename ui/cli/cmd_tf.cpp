// `vistf tf export|import`: a vistf TF written for 3D Slicer, ParaView/VTK or niivue with
// what the conversion loses, and their files read as vistf TFs.
#include <cstdio>
#include <filesystem>

#include "compute/interop/tf_export.hpp"
#include "engine/gpu/context.hpp"
#include "engine/io/volume_reader.hpp"
#include "engine/tf/interop/foreign_tf.hpp"
#include "engine/tf/presets.hpp"
#include "engine/util/errors.hpp"
#include "ui/cli/arg_parser.hpp"
#include "ui/cli/commands.hpp"
#include "ui/cli/report.hpp"
#include "ui/cli/volume_options.hpp"

namespace vistf::cli {

namespace {

const char* const kHelp =
    "usage: vistf tf export TF --to FORMAT -o OUT [--volume FILE] [options] [--report FILE.json]\n"
    "       vistf tf import FILE[:NAME] -o TF.json [--report FILE.json]\n"
    "       vistf tf list PRESETS.xml|PARAVIEW.json\n"
    "\n"
    "export writes a TF (a vistf TF file, a preset or another tool's file, as --tf takes it) for\n"
    "another tool, and measures what the conversion loses on the volume the TF is for:\n"
    "  --to slicer-vp     3D Slicer .vp: scalar opacity(x) x gradient opacity(|grad|), colour(x);\n"
    "                     the 2-D table's best separable fit, weighted by bin occurrence\n"
    "  --to slicer-json   3D Slicer .vp.json (volume-property-schema-v1.0.0), the same fit\n"
    "  --to paraview      ParaView colour-map/opacity preset .json: 1-D, opacity(x)\n"
    "  --to vtk           the 2-D table as a float RGBA .vti for vtkVolumeProperty::\n"
    "                     SetTransferFunction2D (ParaView >= 5.11, pyvista, VTK >= 8.1), and\n"
    "                     OUT_apply.py beside it, which applies it (python3 OUT_apply.py VOLUME)\n"
    "  --to niivue        niivue colormap .json of the 1-D form, and OUT_apply.js beside it with\n"
    "                     the nv.setGradientOpacity exponent that fits the gradient axis best\n"
    "Which keeps the most: vtk, the 2-D table itself. It shows what the TF shows, within\n"
    "resampling, where the TF's gradients fit VTK's axis (0 .. 0.25 x the data range per mean\n"
    "voxel spacing; the report's vtk_gradient_clamped gives the share of voxels above it).\n"
    "Slicer's separable form is close for bone-like TFs and worse for boundary TFs; the 1-D\n"
    "forms lose the gradient axis. The report gives every format's loss:\n"
    "  opacity_l2      relative L2 error of the opacity over the bins voxels fall in\n"
    "  js_divergence   D_JS of the visibility of the TF as that tool renders it (vistf renders\n"
    "                  the form) to the target: the auto-TF's own target when the TF is one,\n"
    "                  otherwise the visibility of the TF itself\n"
    "  js_to_original  D_JS of that visibility to the TF's own (0: shows the same); keeps_most\n"
    "                  names the format where it is lowest\n"
    "Units: x in the volume's units as the TF's domain gives them (HU for CT); |grad| in data\n"
    "units per mean voxel spacing by central differences, as VTK 9.1's GPU ray caster (and so\n"
    "Slicer) measures it; opacity per 1 mm (Slicer's and ParaView's unit distance), per the\n"
    "TF's own length in .vp.json, and per sample of vistf's step in the .vti (VTK applies a\n"
    "2-D table per sample; OUT_apply.py sets that step on the mapper).\n"
    "  --volume FILE      the volume the TF is for (default: the one its provenance names)\n"
    "  --name NAME        the name inside the file: a ParaView preset's Name, niivue's colormap\n"
    "                     key (default: OUT's name; Slicer's .vp and .vp.json hold none)\n"
    "  --tf-units auto|hu|range  how a preset TF fits the volume (as render's)\n"
    "  --views N          viewpoints of the loss's visibility, default 6 (the axis views)\n"
    "  --vtk-size WxH     texels of the vtk table, default 256x256\n"
    "\n"
    "import writes another tool's file as a vistf TF file (the same as --tf FILE anywhere):\n"
    "Slicer .vp, .vp.json, a presets.xml preset (FILE.xml:CT-AAA), a ParaView preset\n"
    "(FILE.json[:NAME]) or a niivue colormap (.json, with min and max), in the file's own units.\n"
    "A malformed or foreign file is named with its line or field (exit 3).\n"
    "list prints the presets a Slicer presets.xml or ParaView preset file holds.\n\n";

int tf_list(ArgParser& args, const GlobalOptions& global) {
    const auto files = args.positionals();
    args.finish();
    if (files.size() != 1) throw UsageError("tf list takes exactly one presets.xml or ParaView preset file (see vistf tf --help)");
    for (const auto& p : foreign_presets(files[0])) tell(global, "%s%s\n", p.name.c_str(), p.usable ? "" : "  (a colour map without opacity: not a TF)");
    return 0;
}

int tf_import(ArgParser& args, const GlobalOptions& global) {
    Report report("tf import", args.value("--report"));
    const auto out = args.value("-o");
    const auto files = args.positionals();
    args.finish();
    if (files.size() != 1) throw UsageError("tf import takes exactly one FILE[:NAME] (see vistf tf --help)");
    if (!out) throw UsageError("tf import needs -o TF.json");
    const std::string file = tf_argument_file(files[0]);
    check_outputs({{"-o", out, {".json"}}}, {file});
    const TransferFunction tf = import_foreign_tf(files[0]);
    save_transfer_function(*out, tf);
    tell(global, "wrote %s\n", out->c_str());
    report.json()["input"] = files[0];
    report.json()["outputs"] = {*out};
    report.json()["imported"] = tf.provenance["imported"]["format"];
    report.write();
    return 0;
}

int tf_export(ArgParser& args, const GlobalOptions& global) {
    Report report("tf export", args.value("--report"));
    const auto to = args.value("--to");
    const auto out = args.value("-o");
    const auto volume_arg = args.value("--volume");
    const auto name = args.value("--name");
    const auto units_arg = args.value("--tf-units");
    const TfUnits units = parse_tf_units(units_arg.value_or("auto"));
    const auto views = args.integer("--views", 1, 1000);
    const auto vtk_size = args.value("--vtk-size");
    const io::ReadOptions read_options = parse_volume_options(args, global);
    const auto files = args.positionals();
    args.finish();
    if (files.size() != 1) throw UsageError("tf export takes exactly one TF (see vistf tf --help)");
    if (!to) throw UsageError("tf export needs --to FORMAT (" + export_format_names() + ")");
    const auto format = parse_tf_export_format(*to);
    if (!format) throw UsageError("--to must be one of " + export_format_names() + ", got \"" + *to + "\"");
    const std::string extension = file_extension_of(*format);
    if (!out) throw UsageError("tf export needs -o OUT" + extension);
    if (vtk_size && *format != TfExportFormat::vtk) throw UsageError("--vtk-size applies to --to vtk only");
    TfExportParams p = export_params_for(*out, *format);
    if (name) p.name = *name;
    if (views) {
        p.visibility.views = static_cast<int>(*views);
        p.views_given = true;
    }
    if (vtk_size) {
        const auto wh = parse_extent(*vtk_size, 2, "--vtk-size", 2, 4096, "WxH");
        p.vtk_width = static_cast<std::uint32_t>(wh[0]);
        p.vtk_height = static_cast<std::uint32_t>(wh[1]);
    }
    const TfChoice choice = choose_tf(files[0]);
    const std::string volume_path = volume_arg ? *volume_arg : provenance_volume(choice.file ? &*choice.file : nullptr);
    const std::vector<std::string> inputs{tf_argument_file(files[0]), volume_path};
    const std::filesystem::path out_path(*out);
    check_outputs({{"-o", out, {extension}}}, inputs);
    if (const char* script = script_suffix_of(*format))  // the script beside OUT, before any work
        check_outputs({{"-o (the script beside it)", exported_path(out_path, {script, ""}).string()}}, inputs);

    const Volume volume = io::read_volume(volume_path, read_options);
    warn(volume.warnings, report.json());  // what the reader repaired or chose (a 4-D file's frame, a slice gap)
    const TransferFunction tf = choice.for_volume(volume, units);
    warn(tf_fit_warnings(choice, tf, volume, volume_path, units), report.json());
    report.stage("read");
    const VolumeRenderData vol = prepare_volume(volume, tf.gradient_max);
    gpu::ContextOptions co;
    co.device_name = global.device;
    gpu::Context ctx(gpu::with_environment(co));
    const DeviceVolume device_volume(ctx, vol);
    report.stage("prepare");
    const TfExportResult r = export_tf(device_volume, tf, p, *global.progress);
    report.stage("export");
    write_exported_files(r, out_path);
    report.stage("write");

    std::vector<std::string> written;
    for (const auto& f : r.files) written.push_back(exported_path(out_path, f).string());
    for (const auto& w : written) tell(global, "wrote %s\n", w.c_str());
    if (r.exact_functions) tell(global, "%s: the file's own functions, as they were read\n", name_of(r.format));
    tell(global, "%s (%s): opacity L2 %.3f, D_JS %.4f to %s (the TF itself: %.4f), %.4f to what the TF itself shows; %s keeps the most\n",
         name_of(r.format), form_of(r.format), r.loss().opacity_l2, r.loss().js_divergence, r.target.c_str(), r.js_divergence_original,
         r.loss().js_to_original, name_of(r.keeps_most));
    if (r.niivue_gradient_exponent)
        tell(global, "niivue: nv.setGradientOpacity(%.2f), for |grad| over 0 .. %.4g per mm (in %s)\n", *r.niivue_gradient_exponent, r.niivue_gradient_max,
             exported_path(out_path, {"_apply.js", ""}).string().c_str());
    if (r.format == TfExportFormat::vtk && r.vtk_gradient_clamped > 0.001)
        tell(global, "vtk: %.1f%% of the voxels have a gradient the TF tells apart above VTK's axis (0.25 x the range per mean voxel spacing); they fall in its top row\n",
             100 * r.vtk_gradient_clamped);

    auto& j = report.json();
    j.update(to_json(r));
    j["tf"] = files[0];
    j["volume"] = volume_path;
    j["device"] = ctx.device_name();
    j["outputs"] = written;
    report.write();
    return 0;
}

}  // namespace

int cmd_tf(std::vector<std::string> argv, const GlobalOptions& global) {
    if (argv.empty() || argv[0] == "--help" || argv[0] == "-h") {
        std::fputs(kHelp, stdout);
        return argv.empty() ? 2 : 0;
    }
    const std::string sub = argv[0];
    ArgParser args("tf " + sub, std::vector<std::string>(argv.begin() + 1, argv.end()));
    if (args.flag("--help")) {
        std::fputs(kHelp, stdout);
        if (sub == "export") std::fputs(kVolumeOptionsHelp, stdout);
        return 0;
    }
    if (sub == "export") return tf_export(args, global);
    if (sub == "import") return tf_import(args, global);
    if (sub == "list") return tf_list(args, global);
    throw UsageError("unknown tf command \"" + sub + "\" (export, import or list; see vistf tf --help)");
}

}  // namespace vistf::cli
