// The TF tab's Export... (issue 33): its paths and checks without a window, the job on
// lavapipe, and build/vistf-viewer scripts under Xvfb that export, read the loss from the
// frame log, report a bad path in the window, and drop a stale export without writing.
#include <chrono>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/tf/interop/foreign_tf.hpp"
#include "engine/tf/presets.hpp"
#include "engine/util/errors.hpp"
#include "tests/support/gpu_env.hpp"
#include "tests/support/paths.hpp"
#include "tests/support/run_cli.hpp"
#include "tests/viewer/viewer_runner.hpp"
#include "ui/viewer/scene.hpp"
#include "ui/viewer/script.hpp"
#include "ui/viewer/tf_export_job.hpp"
#include "ui/viewer/tf_export_view.hpp"

namespace vistf::test {
namespace {

using viewer::check_export_path;
using viewer::default_export_path;

std::string path_error(const std::filesystem::path& p, TfExportFormat f, const std::vector<std::string>& inputs = {}) {
    try {
        check_export_path(p, f, inputs);
    } catch (const UsageError& e) {
        return e.what();
    }
    return "";
}

std::string script_error(const std::string& text) {
    try {
        viewer::parse_script(text, "s.json");
    } catch (const UsageError& e) {
        return e.what();
    }
    return "";
}

TEST(ViewerExport, TheDefaultPathIsBesideTheVolumeNamedAfterItAndTheFormat) {
    const auto dir = scratch_dir();
    EXPECT_EQ(default_export_path((dir / "head.nii.gz").string(), TfExportFormat::slicer_vp), (dir / "head_slicer-vp.vp").string());
    EXPECT_EQ(default_export_path((dir / "head.nhdr").string(), TfExportFormat::slicer_json), (dir / "head_slicer-json.vp.json").string());
    EXPECT_EQ(default_export_path((dir / "series/").string(), TfExportFormat::vtk), (dir / "series_vtk.vti").string());  // a DICOM folder
    EXPECT_EQ(default_export_path((dir / "a.slc").string(), TfExportFormat::paraview), (dir / "a_paraview.json").string());
    // A folder that takes no files (a missing one here): the current folder.
    EXPECT_EQ(default_export_path("/no-such-folder/ch2.nii.gz", TfExportFormat::niivue), "ch2_niivue.json");
    EXPECT_EQ(default_export_path("", TfExportFormat::vtk), "vistf_tf_vtk.vti");

    viewer::TfExportSettings s;
    viewer::refresh_default_path(s, (dir / "v.nii").string());
    EXPECT_EQ(s.path, (dir / "v_vtk.vti").string());
    s.format = 0;
    viewer::refresh_default_path(s, (dir / "v.nii").string());
    EXPECT_EQ(s.path, (dir / "v_slicer-vp.vp").string()) << "a new format moves the default path along";
    s.path = "mine.vp";
    s.path_edited = true;
    viewer::refresh_default_path(s, (dir / "w.nii").string());
    EXPECT_EQ(s.path, "mine.vp") << "a path typed by hand stays";
}

TEST(ViewerExport, ParamsAreTheClisForTheSamePath) {
    const TfExportParams vp = export_params_for("out/bone.vp.json", TfExportFormat::slicer_json);
    EXPECT_EQ(vp.file_name, "bone.vp.json");
    EXPECT_EQ(vp.name, "bone");
    EXPECT_EQ(vp.format, TfExportFormat::slicer_json);
    const TfExportParams vti = export_params_for("/tmp/x/head.vti", TfExportFormat::vtk);
    EXPECT_EQ(vti.file_name, "head.vti");
    EXPECT_EQ(vti.name, "head");
}

TEST(ViewerExport, ABadPathIsNamedBeforeAnyWork) {
    const auto dir = scratch_dir();
    EXPECT_EQ(path_error(dir / "ok.vti", TfExportFormat::vtk), "");
    EXPECT_EQ(path_error(dir / "ok.vp.json", TfExportFormat::slicer_json), "");
    EXPECT_NE(path_error(dir / "missing" / "a.vti", TfExportFormat::vtk).find("missing does not exist"), std::string::npos);
    EXPECT_NE(path_error(dir / "a.json", TfExportFormat::slicer_json).find("slicer-json writes a .vp.json file"), std::string::npos);
    EXPECT_NE(path_error(dir / "a.vp", TfExportFormat::vtk).find("vtk writes a .vti file"), std::string::npos);
    EXPECT_NE(path_error("", TfExportFormat::slicer_vp).find("give the file"), std::string::npos);
    std::filesystem::create_directories(dir / "folder.vti");
    EXPECT_NE(path_error(dir / "folder.vti", TfExportFormat::vtk).find("is a folder"), std::string::npos);
    std::ofstream(dir / "tf.json") << "{}";  // the TF file loaded: a paraview export must not replace it
    EXPECT_NE(path_error(dir / "tf.json", TfExportFormat::paraview, {(dir / "v.nii").string(), (dir / "tf.json").string()}).find("is read by the viewer"),
              std::string::npos);
}

TEST(ViewerExport, TheScriptActionIsCheckedWhenRead) {
    EXPECT_EQ(script_error(R"([{"export-tf": {"format": "vtk", "path": "a.vti"}}, {"export-tf": {"format": "niivue", "path": "n.json", "wait": false}},
                               {"wait": "export"}, {"cancel": "export"}])"),
              "");
    EXPECT_NE(script_error(R"([{"export-tf": {"format": "slicer", "path": "a.vp"}}])").find("action 1: export-tf \"format\" is one of slicer-vp, slicer-json"),
              std::string::npos);
    EXPECT_NE(script_error(R"([{"export-tf": {"format": "vtk"}}])").find("\"export-tf\" takes"), std::string::npos);
    EXPECT_NE(script_error(R"([{"export-tf": {"format": "vtk", "path": "a.vti", "to": 1}}])").find("unknown export-tf field \"to\""), std::string::npos);
    EXPECT_NE(script_error(R"([{"export-tf": {"format": "vtk", "path": "a.vti", "wait": 1}}])").find("\"wait\" is true"), std::string::npos);
}

class ViewerExportJob : public GpuTest {};

// The job reads its snapshot and writes no file: the window thread writes them once it has
// checked that the export still belongs to what is open.
TEST_F(ViewerExportJob, MeasuresEveryFormatAndWritesNothing) {
    viewer::Scene scene(ctx());
    scene.open(corpus("good/le.nii").string());
    TransferFunction tf = *fit_preset("mr-head", scene.volume());
    tf.gradient_max = 7.5;
    const std::uint64_t tfs = scene.tf_generation();
    scene.set_tf(tf);
    EXPECT_EQ(scene.volume_generation(), 1u);
    EXPECT_EQ(scene.tf_generation(), tfs + 1) << "each TF set is a new owner";
    // The snapshot is prepared for the TF's gradient maximum now, not at the next render.
    EXPECT_DOUBLE_EQ(scene.render_data_for_tf()->gradient_max, 7.5);
    const auto out = scratch_dir() / "le.vti";
    const viewer::JobOwner owner{scene.volume_generation(), scene.tf_generation(), std::nullopt};
    auto job = viewer::start_tf_export(ctx(), scene.render_data_for_tf(), scene.tf(), export_params_for(out, TfExportFormat::vtk), out, owner);
    job->stop();  // cancels: the job may or may not have finished first
    auto done = viewer::start_tf_export(ctx(), scene.render_data_for_tf(), scene.tf(), export_params_for(out, TfExportFormat::vtk), out, owner);
    while (!done->finished()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    ASSERT_EQ(done->error(), "");
    EXPECT_EQ(done->request().out, out);
    EXPECT_EQ(done->request().format, TfExportFormat::vtk);
    const auto r = done->take_result();
    ASSERT_TRUE(r);
    EXPECT_EQ(r->formats.size(), std::size(kTfExportFormats));
    EXPECT_EQ(r->files.size(), 2u) << "the .vti and its _apply.py";
    EXPECT_FALSE(std::filesystem::exists(out)) << "the job wrote its file itself";
    EXPECT_FALSE(done->take_result()) << "a result is taken once";
}

std::filesystem::path neghip() { return shared_data("sim/neghip.slc"); }

nlohmann::json exports_of(const std::filesystem::path& frame_log) { return read_json(frame_log).at("exports"); }

const nlohmann::json& loss_of(const nlohmann::json& e, const std::string& format) {
    for (const auto& f : e.at("formats"))
        if (f.at("format") == format) return f;
    throw std::runtime_error("no loss for " + format);
}

// An auto TF designed in the viewer, exported for Slicer and VTK: the files are those the
// tools read, and the frame log has each format's loss, the chosen one's and which keeps the most.
TEST(Viewer, ExportsTheTfForSlicerAndVtkWithItsLoss) {
    VISTF_REQUIRE_XVFB();
    VISTF_REQUIRE_SHARED(neghip());
    const auto dir = scratch_dir();
    const auto vp = dir / "n.vp", vti = dir / "n.vti", log = dir / "frames.json", shot = dir / "shot.png";
    const auto r = run_viewer(dir, "[{\"open\": " + json_str(neghip()) + "}, {\"set\": {\"name\": \"iterations\", \"value\": 3}}, {\"run\": \"auto-tf\"}, "
                                   "{\"wait\": \"auto-tf\"}, {\"panel\": \"tf\"}, {\"export-tf\": {\"format\": \"slicer-vp\", \"path\": " + json_str(vp) + "}}, "
                                   "{\"expect\": {\"status\": \"exported slicer-vp: opacity L2\"}}, {\"export-tf\": {\"format\": \"vtk\", \"path\": " + json_str(vti) + "}}, "
                                   "{\"expect\": {\"status\": \"exported vtk\"}}, {\"expect\": {\"error\": false}}, {\"screenshot\": " + json_str(shot) + "}]",
                              "--size 1000x700 --frame-log '" + log.string() + "'");
    ASSERT_EQ(r.code, 0) << r.err;
    // Slicer's .vp: nine lines, read back as Slicer would give it to vistf.
    std::ifstream in(vp);
    int lines = 0;
    for (std::string line; std::getline(in, line);) ++lines;
    EXPECT_EQ(lines, 9);
    EXPECT_TRUE(load_foreign_tf(vp.string()).has_value()) << slurp(vp).substr(0, 200);
    const std::string table = slurp(vti);
    EXPECT_NE(table.find("<VTKFile"), std::string::npos);
    EXPECT_NE(table.find("ImageData"), std::string::npos);
    const std::string apply = slurp(dir / "n_apply.py");
    EXPECT_NE(apply.find("n.vti"), std::string::npos) << "the script opens the table beside it";

    const nlohmann::json exports = exports_of(log);
    ASSERT_EQ(exports.size(), 2u) << exports.dump(1);
    const auto& slicer = exports[0];
    const auto& vtk = exports[1];
    EXPECT_EQ(slicer.at("format"), "slicer-vp");
    EXPECT_EQ(vtk.at("format"), "vtk");
    for (const auto& e : exports) {
        EXPECT_TRUE(e.at("opacity_l2").is_number());
        EXPECT_TRUE(e.at("js_divergence").is_number());
        EXPECT_TRUE(e.at("keeps_most").is_string());
        EXPECT_EQ(e.at("formats").size(), std::size(kTfExportFormats));
        EXPECT_NE(e.at("target").get<std::string>().find("auto-TF"), std::string::npos) << e.at("target");
        EXPECT_FALSE(e.contains("niivue_gradient_exponent"));
    }
    EXPECT_EQ(slicer.at("outputs"), nlohmann::json::array({vp.string()}));
    EXPECT_EQ(vtk.at("outputs"), nlohmann::json::array({vti.string(), (dir / "n_apply.py").string()}));
    // The 2-D table keeps more of this TF than Slicer's separable form.
    EXPECT_LE(vtk.at("js_divergence").get<double>(), slicer.at("js_divergence").get<double>());
    EXPECT_EQ(loss_of(vtk, "slicer-vp").at("js_divergence"), slicer.at("js_divergence")) << "one TF, one volume: the same losses";
}

TEST(Viewer, ABadExportPathIsReportedInTheWindowAndTheViewerCarriesOn) {
    VISTF_REQUIRE_XVFB();
    VISTF_REQUIRE_SHARED(neghip());
    const auto dir = scratch_dir();
    const auto log = dir / "frames.json", missing = dir / "missing" / "n.vti";
    const auto r = run_viewer(dir, "[{\"export-tf\": {\"format\": \"vtk\", \"path\": " + json_str(dir / "n.vti") + "}}, {\"expect\": {\"error\": true}}, "
                                   "{\"expect\": {\"status\": \"open a volume first\"}}, {\"open\": " + json_str(neghip()) + "}, "
                                   "{\"export-tf\": {\"format\": \"vtk\", \"path\": " + json_str(missing) + "}}, {\"expect\": {\"error\": true}}, "
                                   "{\"expect\": {\"status\": \"does not exist\"}}, {\"export-tf\": {\"format\": \"slicer-vp\", \"path\": " + json_str(dir / "n.txt") + "}}, "
                                   "{\"expect\": {\"status\": \"writes a .vp file\"}}, {\"export-tf\": {\"format\": \"niivue\", \"path\": " + json_str(dir / "n.json") + "}}, "
                                   "{\"expect\": {\"status\": \"exported niivue\"}}]",
                              "--size 1000x700 --frame-log '" + log.string() + "'");
    ASSERT_EQ(r.code, 0) << r.err;  // errors in the window, as a bad file's are: the script goes on
    EXPECT_NE(r.err.find("missing does not exist"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(missing.parent_path()));
    const nlohmann::json exports = exports_of(log);
    ASSERT_EQ(exports.size(), 1u) << "only the good path ran: " << exports.dump(1);
    EXPECT_TRUE(exports[0].at("niivue_gradient_exponent").is_number()) << "niivue's setGradientOpacity exponent";
    // A format the viewer does not know fails the script before any window (exit 2).
    const auto typo = run_viewer(dir, "[{\"export-tf\": {\"format\": \"slicer\", \"path\": \"a.vp\"}}]");
    EXPECT_EQ(typo.code, 2) << typo.err;
    EXPECT_NE(typo.err.find("export-tf \"format\" is one of"), std::string::npos) << typo.err;
}

// An export still running when the TF changes or another volume opens belongs to what was
// open when it started: it is dropped, and what is at its path stays as it was. Deterministic:
// the script's next action runs before the frame collects the job, however fast it is.
TEST(Viewer, AStaleExportIsDroppedAndNeverWritesOverAFile) {
    VISTF_REQUIRE_XVFB();
    VISTF_REQUIRE_SHARED(neghip());
    const auto dir = scratch_dir();
    const auto out = dir / "theirs.vti", log = dir / "frames.json";
    std::ofstream(out) << "another export's table";
    const std::string start = "{\"export-tf\": {\"format\": \"vtk\", \"path\": " + json_str(out) + ", \"wait\": false}}, ";
    const auto r = run_viewer(dir, "[{\"open\": " + json_str(neghip()) + "}, {\"wait\": \"render\"}, " + start + "{\"tf\": \"ct-bone\"}, {\"wait\": \"export\"}, "
                                   "{\"expect\": {\"status\": \"export dropped (the TF was changed while it ran)\"}}, " + start +
                                   "{\"open\": " + json_str(corpus("good/sform.nii")) + "}, {\"wait\": \"export\"}, {\"frames\": 3}, "
                                   "{\"expect\": {\"status\": \"opened\"}}]",
                              "--size 1000x700 --frame-log '" + log.string() + "'");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(slurp(out), "another export's table") << "a stale export was written over the file";
    EXPECT_FALSE(std::filesystem::exists(dir / "theirs_apply.py"));
    const nlohmann::json exports = exports_of(log);
    ASSERT_EQ(exports.size(), 2u) << exports.dump(1);
    EXPECT_EQ(exports[0].value("dropped", ""), "the TF was changed while it ran");
    EXPECT_EQ(exports[1].value("dropped", ""), "another volume was opened while it ran");
}

TEST(Viewer, ClosingCancelsAnExportAndWritesNothing) {
    VISTF_REQUIRE_XVFB();
    VISTF_REQUIRE_SHARED(neghip());
    const auto dir = scratch_dir();
    const auto out = dir / "n.vti";
    // After a full frame the next ones draw the panel only: the close comes a frame or two
    // after the start, while the export (several hundred ms on lavapipe) runs.
    const auto r = run_viewer(dir, "[{\"open\": " + json_str(neghip()) + "}, {\"wait\": \"render\"}, {\"export-tf\": {\"format\": \"vtk\", \"path\": " +
                                       json_str(out) + ", \"wait\": false}}, {\"close\": true}]");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("vistf-viewer: closing: export cancelled"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(Viewer, ASlicerPresetOpensAsATfAndExportsAsItWas) {
    VISTF_REQUIRE_XVFB();
    const auto ct = shared_data("ct/totalseg/example_ct_sm.nii.gz"), presets = shared_interop("slicer_presets.xml");
    VISTF_REQUIRE_SHARED(ct);
    VISTF_REQUIRE_SHARED(presets);
    const auto dir = scratch_dir();
    const auto vp = dir / "bone.vp";
    const auto r = run_viewer(dir, "[{\"open\": " + json_str(ct) + "}, {\"tf\": " + json_str(presets.string() + ":CT-Bone") + "}, {\"expect\": {\"error\": false}}, "
                                   "{\"panel\": \"tf\"}, {\"export-tf\": {\"format\": \"slicer-vp\", \"path\": " + json_str(vp) + "}}, {\"expect\": {\"error\": false}}, "
                                   // Opened as a file (the file tab's path), the .vp is a TF for the volume open.
                                   "{\"open\": " + json_str(vp) + "}, {\"expect\": {\"error\": false}}]");
    ASSERT_EQ(r.code, 0) << r.err;
    std::ifstream in(vp);
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    ASSERT_EQ(lines.size(), 9u);
    EXPECT_EQ(lines[6], "8 -3024 0 -16.4458 0 641.385 0.715686 3071 0.705882") << "the preset's own scalar opacity, unedited";
}

TEST(Viewer, ASlicerTfReadBeforeItsVolumeMeetsItWithTheVolumesGradientUnit) {
    VISTF_REQUIRE_XVFB();
    const auto ct = shared_data("ct/totalseg/example_ct_sm.nii.gz");
    VISTF_REQUIRE_SHARED(ct);
    const auto dir = scratch_dir();
    const auto vp = test::corpus("tf/bone.vp"), out = dir / "again.vp";  // its gradient opacity makes it 2-D
    const auto r = run_viewer(dir, "[{\"tf\": " + json_str(vp) + "}, {\"open\": " + json_str(ct) + "}, {\"expect\": {\"error\": false}}, {\"panel\": \"tf\"}, "
                                   "{\"export-tf\": {\"format\": \"slicer-vp\", \"path\": " + json_str(out) + "}}, {\"expect\": {\"error\": false}}]");
    ASSERT_EQ(r.code, 0) << r.err;
    std::ifstream a(vp), b(out);
    std::vector<std::string> original, exported;
    for (std::string line; std::getline(a, line);) original.push_back(line);
    for (std::string line; std::getline(b, line);) exported.push_back(line);
    ASSERT_EQ(exported.size(), 9u);
    // Unedited and converted for this volume once: the file's own gradient opacity again.
    EXPECT_EQ(exported[7], original[7]);
    EXPECT_EQ(exported[6], original[6]);
}

TEST(Viewer, AnExportNeverWritesOverTheTfFileItWasRead) {
    VISTF_REQUIRE_XVFB();
    const auto ct = shared_data("ct/totalseg/example_ct_sm.nii.gz");
    VISTF_REQUIRE_SHARED(ct);
    const auto dir = scratch_dir();
    const auto nv = dir / "nv.json", pv = dir / "pv.json";
    std::filesystem::copy_file(test::corpus("tf/niivue_colormap.json"), nv);
    std::filesystem::copy_file(test::corpus("tf/paraview_presets.json"), pv);
    const std::string nv_before = slurp(nv), pv_before = slurp(pv);
    // Read by the script's "tf", then exported onto itself; and a FILE:NAME preset onto its FILE.
    const auto r = run_viewer(dir, "[{\"open\": " + json_str(ct) + "}, {\"tf\": " + json_str(nv) + "}, {\"panel\": \"tf\"}, "
                                   "{\"export-tf\": {\"format\": \"niivue\", \"path\": " + json_str(nv) + "}}, {\"expect\": {\"status\": \"read by the viewer\"}}, "
                                   "{\"tf\": " + json_str(pv.string() + ":Test Bone") + "}, "
                                   "{\"export-tf\": {\"format\": \"paraview\", \"path\": " + json_str(pv) + "}}, {\"expect\": {\"status\": \"read by the viewer\"}}]");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(slurp(nv), nv_before);
    EXPECT_EQ(slurp(pv), pv_before);
}

}  // namespace
}  // namespace vistf::test
