// `vistf render FILE --tf TF -o out.png`: headless direct volume rendering to PNG.
#include <cstdio>
#include <filesystem>

#include "compute/visibility/visibility.hpp"
#include "engine/gpu/context.hpp"
#include "engine/io/payload.hpp"
#include "engine/io/volume_reader.hpp"
#include "engine/render/exposure.hpp"
#include "engine/render/gpu_renderer.hpp"
#include "engine/render/image_io.hpp"
#include "engine/render/reference_renderer.hpp"
#include "engine/tf/interop/foreign_tf.hpp"
#include "engine/tf/presets.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"
#include "ui/cli/arg_parser.hpp"
#include "ui/cli/commands.hpp"
#include "ui/cli/report.hpp"
#include "ui/cli/view_options.hpp"
#include "ui/cli/volume_options.hpp"

namespace vistf::cli {

namespace {

constexpr std::uint32_t kSheetTile = 256;  // auto-tf --render uses the same

const char* const kHelp =
    "usage: vistf render FILE --tf TF -o OUT.png [options] [--report FILE.json]\n"
    "\n"
    "Direct volume rendering by GPU ray casting, written to PNG.\n"
    "  --tf TF                 transfer-function file, or a preset: ct-bone ct-soft-tissue ct-lung\n"
    "                          ct-vessels mr-brain mr-head\n"
    "  --tf-units auto|hu|range  how a preset fits the volume. auto (default): CT presets in\n"
    "                          Hounsfield units when the data reads as HU (DICOM modality CT, or\n"
    "                          air near -1000), else fractions of the value range; MR presets at\n"
    "                          percentiles of the foreground (above Otsu's threshold). hu forces\n"
    "                          HU, range fractions of the value range. The report's tf_fit says\n"
    "                          which was used\n"
    "  --view V                +x -x +y -y +z -z (camera on that side); repeat for several\n"
    "  --views all6|N          the six axis views (all6 or 6), or N viewpoints spread on a sphere\n"
    "                          (auto-tf's --views N); each written beside OUT.png, and a sheet\n"
    "  --azimuth A             orbit camera: degrees about +z (0 = on +x), default 30\n"
    "  --elevation E           degrees above the xy plane, default 20\n"
    "  --distance D            eye distance in bounding-sphere radii (default: just fits)\n"
    "  --fov F                 vertical field of view in degrees, default 30\n"
    "  --ortho                 orthographic projection\n"
    "  --size WxH              image size, default 512x512 (256x256 per view with several views:\n"
    "                          the sheet auto-tf --render writes)\n"
    "  --step S                sample distance in voxels, default 0.5\n"
    "  --shading on|off        Blinn-Phong shading from the gradient, default on\n"
    "  --background R,G,B[,A]  background colour in [0, 1], default 0,0,0,1\n"
    "  --exposure auto|G       display gain on the rendered colour before the background: auto\n"
    "                          (default) meters the foreground to a mean luma of 115/255, gain 1..16,\n"
    "                          never darkening; G fixes it (1 = as rendered). The TF is unchanged\n"
    "  --seed N                seed of the jittered ray starts, default 1; --no-jitter turns jitter off\n"
    "  --no-skipping           turn empty-space skipping off (the image is the same)\n"
    "  --reference             render with the C++ reference renderer instead of the GPU\n"
    "  --save-tf FILE.json     write the TF with its \"auto\" domains resolved for this volume\n"
    "With several views, each is written as OUT_<view>.png (px mx py my pz mz) and OUT.png\n"
    "is a contact sheet of all of them.\n\n";

std::array<std::uint32_t, 2> parse_size(const std::string& s) {
    const auto wh = parse_extent(s, 2, "--size", 1, 16384, "WxH");
    return {static_cast<std::uint32_t>(wh[0]), static_cast<std::uint32_t>(wh[1])};
}

// "+x" -> "px", "-z" -> "mz"; the spread viewpoints keep their names ("v7").
std::string view_suffix(const std::string& v) { return v[0] == '+' || v[0] == '-' ? std::string(v[0] == '+' ? "p" : "m") + v[1] : v; }

std::filesystem::path with_suffix(const std::filesystem::path& out, const std::string& suffix) {
    return out.parent_path() / (out.stem().string() + "_" + suffix + out.extension().string());
}

}  // namespace

int cmd_render(std::vector<std::string> argv, const GlobalOptions& global) {
    ArgParser args("render", std::move(argv));
    if (args.flag("--help")) {
        std::fputs(kHelp, stdout);
        std::fputs(kFrameOptionsHelp, stdout);
        std::fputs(kVolumeOptionsHelp, stdout);
        return 0;
    }
    Report report("render", args.value("--report"));
    const auto tf_arg = args.value("--tf");
    const TfUnits tf_units = parse_tf_units(args.value("--tf-units").value_or("auto"));
    const auto out_arg = args.value("-o");
    std::vector<std::string> views = args.values("--view");
    std::vector<CameraSpec> spread;  // --views N (not 6): viewpoints on a sphere, as auto-tf's
    if (const auto all = args.value("--views")) {
        if (!views.empty()) throw UsageError("give either --view or --views, not both");
        const int n = parse_views(*all);
        if (n == 6) {
            views = axis_view_names();
        } else {
            spread = visibility_cameras(n);
            for (int i = 0; i < n; ++i) views.push_back("v" + std::to_string(i + 1));
        }
    }
    CameraSpec cam;
    const auto az = args.number("--azimuth", -360, 360), el = args.number("--elevation", -90, 90);
    if (az) cam.azimuth_deg = *az;
    if (el) cam.elevation_deg = *el;
    if ((az || el) && !views.empty()) throw UsageError("give either --view/--views or --azimuth/--elevation, not both");
    if (const auto d = args.number("--distance", 1.01, 1000)) cam.distance = *d;
    if (const auto f = args.number("--fov", 1, 150)) cam.fov_deg = *f;
    cam.orthographic = args.flag("--ortho");
    const ViewFrameOptions frame_opts = frame_options(args);
    RenderSettings s;
    if (const auto sz = args.value("--size")) {
        const auto wh = parse_size(*sz);
        s.width = wh[0];
        s.height = wh[1];
    } else if (views.size() > 1) {
        s.width = s.height = kSheetTile;  // the sheet auto-tf --render writes
    }
    if (const auto st = args.number("--step", 0.01, 16)) s.step = *st;
    if (const auto sh = args.value("--shading")) {
        if (*sh != "on" && *sh != "off") throw UsageError("--shading must be on or off, got \"" + *sh + "\"");
        s.shading = *sh == "on";
    }
    if (const auto bg = args.value("--background")) {
        const auto parts = text::split(*bg, ",");
        if (parts.size() != 3 && parts.size() != 4) throw UsageError("--background must be R,G,B or R,G,B,A in [0, 1]");
        for (std::size_t k = 0; k < parts.size(); ++k) {
            const auto v = text::parse_double(parts[k]);
            if (!v || *v < 0 || *v > 1) throw UsageError("--background values must be numbers in [0, 1], got \"" + *bg + "\"");
            s.background[k] = static_cast<float>(*v);
        }
    }
    if (const auto seed = args.integer("--seed", 0, 0xffffffffll)) s.seed = static_cast<std::uint32_t>(*seed);
    if (args.flag("--no-jitter")) s.jitter = false;
    if (args.flag("--no-skipping")) s.skipping = false;
    s.exposure = exposure_option(args);
    const bool reference = args.flag("--reference");
    const auto save_tf = args.value("--save-tf");
    const io::ReadOptions read_options = parse_volume_options(args, global);
    const auto files = args.positionals();
    args.finish();
    if (files.size() != 1) throw UsageError("render takes exactly one FILE (see vistf render --help)");
    if (!tf_arg) throw UsageError("render needs --tf (a file or a preset)");
    if (!out_arg) throw UsageError("render needs -o OUT.png");
    if (spread.empty())
        for (const auto& v : views)
            if (!is_axis_view(v)) throw UsageError("unknown view \"" + v + "\" (use +x -x +y -y +z -z, or --views all6)");
    check_outputs({{"-o", out_arg, {".png"}}, {"--save-tf", save_tf, {".json"}}}, {files[0], tf_argument_file(*tf_arg)});
    const std::filesystem::path out(*out_arg);
    const TfChoice tf_choice = choose_tf(*tf_arg);

    const Volume volume = io::read_volume(files[0], read_options);
    warn(volume.warnings, report.json());  // what the reader repaired or chose (a 4-D file's frame, a slice gap)
    const TransferFunction tf = tf_choice.for_volume(volume, tf_units);
    warn(tf_fit_warnings(tf_choice, tf, volume, files[0], tf_units), report.json());
    cam.frame = view_frame(volume.patient_axes, frame_opts);
    report.json()["frame"] = volume.frame;  // of a 4-D file; frames: how many it holds
    report.json()["frames"] = volume.frames;
    report.stage("read");
    global.progress->report("gradients", 0);
    const VolumeRenderData vol = prepare_volume(volume, tf.gradient_max);
    global.progress->report("gradients", 1);
    const TfRenderData tfd = prepare_tf(tf, vol, s.step);
    report.stage("prepare");

    std::vector<CameraSpec> cams;
    if (views.empty()) cams.push_back(cam);
    for (std::size_t i = 0; i < views.size(); ++i) {
        CameraSpec c = cam;
        if (spread.empty()) {
            c.axis_view = views[i];
        } else {
            c.azimuth_deg = spread[i].azimuth_deg;
            c.elevation_deg = spread[i].elevation_deg;
            c.axis_view = spread[i].axis_view;
        }
        cams.push_back(c);
    }
    std::vector<RenderParams> params;
    // Rendered over a transparent background; expose() applies the gain and composites it.
    for (const auto& c : cams) params.push_back(make_render_params(make_camera(c, vol.extent), for_exposure(s), vol, tfd));

    std::vector<RgbaImage> images;
    std::string device = "cpu reference";
    if (reference) {
        for (const auto& p : params) images.push_back(render_reference(vol, tfd, p));
        report.stage("render");
    } else {
        gpu::ContextOptions options;
        options.device_name = global.device;
        gpu::Context ctx(gpu::with_environment(options));
        device = ctx.device_name();
        GpuRenderer renderer(ctx, vol);
        renderer.set_transfer_function(tfd);
        report.stage("upload");
        global.progress->report("render", 0);
        images = renderer.render_batch(params);
        global.progress->report("render", 1);
        report.stage("render");
    }

    const ExposureStats exposure = expose(images, s.exposure, s.background);  // one gain for all views

    std::vector<std::string> written;
    if (images.size() == 1) {
        write_png(out, images[0]);
        written.push_back(out.string());
    } else {
        for (std::size_t i = 0; i < images.size(); ++i) {
            const auto path = with_suffix(out, view_suffix(views[i]));
            write_png(path, images[i]);
            written.push_back(path.string());
        }
        write_png(out, labelled_sheet(images, 3, views));  // each tile named by its view
        written.push_back(out.string());
    }
    if (save_tf) {
        // Pin the resolved domain so the TF means the same thing when loaded again.
        save_transfer_function(*save_tf, pin_domains(tf, vol));
        written.push_back(*save_tf);
    }
    report.stage("write");
    for (const auto& w : written) tell(global, "wrote %s\n", w.c_str());

    auto& j = report.json();
    j["input"] = files[0];
    j["tf"] = *tf_arg;
    j["view_frame"] = cam.frame.convention;
    if (tf.provenance.contains("fit")) j["tf_fit"] = tf.provenance["fit"];
    j["device"] = device;
    j["outputs"] = written;
    j["views"] = views.empty() ? nlohmann::json::array({{{"azimuth", cam.azimuth_deg}, {"elevation", cam.elevation_deg}}}) : nlohmann::json(views);
    j["size"] = {s.width, s.height};
    j["step_voxels"] = s.step;
    j["shading"] = s.shading;
    j["exposure_gain"] = exposure.gain;
    j["foreground_luma"] = exposure.foreground_luma;
    j["orthographic"] = cam.orthographic;
    j["seed"] = s.seed;
    j["jitter"] = s.jitter;
    j["intensity_domain"] = tfd.intensity_domain;
    j["gradient_max"] = vol.gradient_max;
    j["dims"] = {vol.dims[0], vol.dims[1], vol.dims[2]};
    j["spacing"] = {vol.spacing[0], vol.spacing[1], vol.spacing[2]};
    report.write();
    return 0;
}

}  // namespace vistf::cli
