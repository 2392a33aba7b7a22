// `vistf tf export|import` as a user runs them, on a real CT: every format written in the
// form its tool reads, the loss reported, numbers kept through export -> import -> export,
// Slicer's schema met, other tools' files usable wherever --tf is, and bad files exit 3.
#include <fstream>
#include <regex>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/gpu_env.hpp"
#include "tests/support/paths.hpp"
#include "tests/support/run_cli.hpp"

using namespace vistf;
using test::q;
using test::run_vistf;

namespace {

std::filesystem::path ct() { return test::shared_data("ct/totalseg/example_ct_sm.nii.gz"); }

// One auto-TF of the CT per test binary run (a second each).
const std::filesystem::path& auto_tf() {
    static const std::filesystem::path tf = [] {
        const auto dir = std::filesystem::temp_directory_path() / "vistf-tests" / "tf-cli";
        std::filesystem::create_directories(dir);
        const auto path = dir / "ct_tf.json";
        const auto r = run_vistf("--quiet auto-tf " + q(ct()) + " -o " + q(path));
        if (r.code != 0) ADD_FAILURE() << r.err;
        return path;
    }();
    return tf;
}

std::vector<double> numbers_in(const std::string& text) {
    std::vector<double> v;
    static const std::regex number(R"([-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?)");
    for (auto it = std::sregex_iterator(text.begin(), text.end(), number); it != std::sregex_iterator(); ++it) v.push_back(std::stod(it->str()));
    return v;
}

void expect_same_numbers(const std::string& a, const std::string& b, const std::string& what) {
    const auto x = numbers_in(a), y = numbers_in(b);
    ASSERT_EQ(x.size(), y.size()) << what;
    for (std::size_t k = 0; k < x.size(); ++k) ASSERT_NEAR(x[k], y[k], 1e-6 * std::max(1.0, std::abs(x[k]))) << what << ", number " << k;
}

bool debian_python_has(const std::string& module) { return std::system(("/usr/bin/python3 -c 'import " + module + "' 2>/dev/null").c_str()) == 0; }

}  // namespace

TEST(CliTf, ExportsEveryFormatAsItsToolReadsItAndReportsWhatEachLoses) {
    VISTF_REQUIRE_SHARED(ct());
    const auto dir = test::scratch_dir();
    const std::vector<std::pair<std::string, std::string>> formats = {
        {"slicer-vp", "ct.vp"}, {"slicer-json", "ct.vp.json"}, {"paraview", "ct_pv.json"}, {"vtk", "ct.vti"}, {"niivue", "ct_nv.json"}};
    std::map<std::string, nlohmann::json> reports;
    for (const auto& [format, file] : formats) {
        const auto r = run_vistf("--quiet tf export " + q(auto_tf()) + " --to " + format + " -o " + q(dir / file) + " --report " + q(dir / (format + ".json")));
        ASSERT_EQ(r.code, 0) << format << ": " << r.err;
        ASSERT_TRUE(std::filesystem::exists(dir / file)) << format;
        reports[format] = test::read_json(dir / (format + ".json"));
    }
    // Slicer's .vp: nine lines; the three functions count their values.
    std::ifstream vp(dir / "ct.vp");
    std::vector<std::string> lines;
    for (std::string l; std::getline(vp, l);) lines.push_back(l);
    ASSERT_EQ(lines.size(), 9u);
    for (int k : {6, 7, 8}) EXPECT_EQ(numbers_in(lines[k]).size(), numbers_in(lines[k])[0] + 1) << "line " << k + 1;
    // ParaView: one preset, Points with midpoint 0.5 and sharpness 0.
    const auto pv = test::read_json(dir / "ct_pv.json");
    ASSERT_TRUE(pv.is_array());
    const auto& points = pv[0]["Points"];
    ASSERT_EQ(points.size() % 4, 0u);
    for (std::size_t k = 0; k < points.size(); k += 4) {
        EXPECT_EQ(points[k + 2], 0.5);
        EXPECT_EQ(points[k + 3], 0.0);
    }
    // niivue: makeLut's rules, I ascending from 0 to 255 and every value an integer 0..255.
    const auto nv = test::read_json(dir / "ct_nv.json");
    ASSERT_EQ(nv["I"].front(), 0);
    ASSERT_EQ(nv["I"].back(), 255);
    for (std::size_t k = 1; k < nv["I"].size(); ++k) EXPECT_GT(nv["I"][k].get<int>(), nv["I"][k - 1].get<int>());
    for (const char* c : {"R", "G", "B", "A"}) {
        ASSERT_EQ(nv[c].size(), nv["I"].size());
        for (const auto& v : nv[c]) EXPECT_TRUE(v.is_number_integer() && v.get<int>() >= 0 && v.get<int>() <= 255) << c;
    }
    EXPECT_LT(nv["min"].get<double>(), nv["max"].get<double>());
    EXPECT_TRUE(reports["niivue"].contains("niivue_gradient_exponent"));
    // VTK: the table and the script beside it.
    EXPECT_TRUE(std::filesystem::exists(dir / "ct_apply.py"));
    EXPECT_NE(test::slurp(dir / "ct_apply.py").find("\"ct.vti\""), std::string::npos);

    // The loss: every format in every report; the 2-D table keeps the most, and it shows what
    // the TF itself shows, within resampling; D_JS is measured against the auto-TF's target.
    const auto& vtk = reports["vtk"];
    ASSERT_EQ(vtk["formats"].size(), 5u);
    EXPECT_EQ(vtk["keeps_most"], "vtk");
    EXPECT_NE(vtk["target"].get<std::string>().find("auto-TF"), std::string::npos);
    const double original = vtk["js_divergence_original"].get<double>();
    EXPECT_LE(vtk["js_divergence"].get<double>(), reports["slicer-vp"]["js_divergence"].get<double>());
    // VTK's 2-D axis stops at 0.25 x the range per mean voxel spacing (192 HU/mm on this 3 mm
    // CT), below the auto-TF's gradient domain: the voxels above it are reported.
    EXPECT_GT(vtk["vtk_gradient_clamped"].get<double>(), 0.001);
    EXPECT_GT(reports["slicer-vp"]["opacity_l2"].get<double>(), vtk["opacity_l2"].get<double>());
    // The original's D_JS is the one auto-tf reported for what it shows.
    const auto tf = test::read_json(auto_tf());
    EXPECT_NEAR(original, tf["provenance"]["js_divergence_shown"].get<double>(), 0.005);
}

TEST(CliTf, WhereItsGradientsFitVtksAxisThe2dTableShowsWhatTheTfShows) {
    VISTF_REQUIRE_SHARED(ct());
    const auto dir = test::scratch_dir();
    // The auto-TF on a gradient domain within VTK's axis (0 .. 150 HU/mm < 192).
    auto tf = test::read_json(auto_tf());
    tf["domain"]["gradient"] = {0, 150};
    std::ofstream(dir / "tf.json") << tf.dump();
    const auto r = run_vistf("--quiet tf export " + q(dir / "tf.json") + " --volume " + q(ct()) + " --to vtk -o " + q(dir / "t.vti") + " --report " + q(dir / "r.json"));
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = test::read_json(dir / "r.json");
    EXPECT_EQ(j["keeps_most"], "vtk");
    EXPECT_NEAR(j["js_divergence"].get<double>(), j["js_divergence_original"].get<double>(), 0.01);
    EXPECT_LT(j["js_to_original"].get<double>(), 0.005);
    EXPECT_EQ(j["vtk_gradient_clamped"].get<double>(), 0);
}

TEST(CliTf, ABoneTfIsSeparableSoSlicerLosesNothingOfIt) {
    VISTF_REQUIRE_SHARED(ct());
    const auto dir = test::scratch_dir();
    const auto r = run_vistf("--quiet tf export ct-bone --volume " + q(ct()) + " --to slicer-vp -o " + q(dir / "bone.vp") + " --report " + q(dir / "r.json"));
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = test::read_json(dir / "r.json");
    EXPECT_LT(j["opacity_l2"].get<double>(), 0.01);
    EXPECT_LT(j["js_to_original"].get<double>(), 0.005);
}

TEST(CliTf, ExportImportExportReproducesEveryNumber) {
    VISTF_REQUIRE_SHARED(ct());
    const auto dir = test::scratch_dir();
    for (const std::string ext : {".vp", ".vp.json"}) {
        const std::string format = ext == ".vp" ? "slicer-vp" : "slicer-json";
        const auto first = dir / ("first" + ext), again = dir / ("again" + ext), imported = dir / ("imported" + ext + ".tf.json");
        ASSERT_EQ(run_vistf("--quiet tf export " + q(auto_tf()) + " --to " + format + " -o " + q(first)).code, 0);
        const auto imp = run_vistf("--quiet tf import " + q(first) + " -o " + q(imported));
        ASSERT_EQ(imp.code, 0) << imp.err;
        const auto r = run_vistf("--quiet tf export " + q(imported) + " --volume " + q(ct()) + " --to " + format + " -o " + q(again) + " --report " + q(dir / "r.json"));
        ASSERT_EQ(r.code, 0) << r.err;
        EXPECT_TRUE(test::read_json(dir / "r.json")["exact_functions"].get<bool>());
        std::string a = test::slurp(first), b = test::slurp(again);
        // The name inside the file follows the output's name (first / again).
        a = std::regex_replace(a, std::regex("first"), "NAME");
        b = std::regex_replace(b, std::regex("again"), "NAME");
        expect_same_numbers(a, b, ext);
    }
}

TEST(CliTf, TheSlicerJsonMeetsSlicersSchema) {
    VISTF_REQUIRE_SHARED(ct());
    const auto schema = test::shared_interop("slicer_volume-property-schema-v1.0.0.json");
    VISTF_REQUIRE_SHARED(schema);
    VISTF_REQUIRE_PRESENT(debian_python_has("jsonschema"), "python3-jsonschema is missing; the set-up installs it",
                          "skipped: /usr/bin/python3 has no jsonschema (apt-get install python3-jsonschema)");
    const auto dir = test::scratch_dir();
    ASSERT_EQ(run_vistf("--quiet tf export " + q(auto_tf()) + " --to slicer-json -o " + q(dir / "t.vp.json")).code, 0);
    const std::string check = "/usr/bin/python3 -c 'import json, sys, jsonschema; jsonschema.validate(json.load(open(sys.argv[1])), json.load(open(sys.argv[2])))' ";
    EXPECT_EQ(std::system((check + q(dir / "t.vp.json") + " " + q(schema)).c_str()), 0);
    // The check can fail: an opacity unit distance below 0 breaks the schema.
    auto bad = test::read_json(dir / "t.vp.json");
    bad["volumeProperties"][0]["components"][0]["scalarOpacityUnitDistance"] = -1;
    std::ofstream(dir / "bad.vp.json") << bad.dump();
    EXPECT_NE(std::system((check + q(dir / "bad.vp.json") + " " + q(schema) + " 2>/dev/null").c_str()), 0);
}

TEST(CliTf, OtherToolsFilesWorkWhereverTfDoes) {
    VISTF_REQUIRE_SHARED(ct());
    VISTF_REQUIRE_SHARED(test::shared_interop("slicer_presets.xml"));
    const auto dir = test::scratch_dir();
    for (const auto& tf : {test::shared_interop("slicer_presets.xml").string() + ":CT-Bone", test::shared_interop("niivue_ct_bones.json").string(),
                           test::shared_interop("slicer_VolumeProperty.vp").string()}) {
        const auto r = run_vistf("--quiet render " + q(ct()) + " --tf " + q(tf) + " --size 96x96 -o " + q(dir / "r.png") + " --report " + q(dir / "r.json"));
        ASSERT_EQ(r.code, 0) << tf << ": " << r.err;
        EXPECT_GT(test::read_json(dir / "r.json")["foreground_luma"].get<double>(), 1) << tf << " shows nothing";
    }
    const auto imp = run_vistf("--quiet tf import " + q(test::shared_interop("slicer_presets.xml").string() + ":CT-AAA") + " -o " + q(dir / "aaa.json"));
    ASSERT_EQ(imp.code, 0) << imp.err;
    const auto aaa = test::read_json(dir / "aaa.json");
    EXPECT_EQ(aaa["domain"]["intensity"], nlohmann::json({-3024.0, 3071.0}));
    EXPECT_EQ(aaa["opacity_unit_mm"], 1.0);
}

TEST(CliTf, BadOrForeignFilesExitThreeNamingTheLineOrPresetAndWriteNothing) {
    VISTF_REQUIRE_SHARED(ct());
    const auto dir = test::scratch_dir();
    std::ofstream(dir / "bad.vp") << "1\n1\n0.4\n0.4\n0.4\n10\n6 0 0 100 1\n4 0 1 255 1\n8 0 0 0 0 100 1 1 1\n";
    auto r = run_vistf("render " + q(ct()) + " --tf " + q(dir / "bad.vp") + " -o " + q(dir / "out.png"));
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.find("bad.vp line 7"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "out.png"));
    const auto presets = test::shared_interop("slicer_presets.xml");
    VISTF_REQUIRE_SHARED(presets);
    r = run_vistf("tf export " + q(presets.string() + ":CT-Nothing") + " --volume " + q(ct()) + " --to vtk -o " + q(dir / "t.vti"));
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.find("has no preset \"CT-Nothing\""), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("CT-AAA"), std::string::npos) << "the names it has are listed: " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "t.vti"));
    std::ofstream(dir / "nv.json") << R"({"R": [0, 255], "G": [0, 255], "B": [0, 255], "A": [0, 255], "I": [0, 255]})";
    r = run_vistf("tf import " + q(dir / "nv.json") + " -o " + q(dir / "nv_tf.json"));
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.find("min"), std::string::npos) << r.err;
    // A TF that names no volume needs --volume (usage, exit 2).
    r = run_vistf("tf export ct-bone --to vtk -o " + q(dir / "t.vti"));
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("--volume"), std::string::npos) << r.err;
}

TEST(CliTf, NoOutputOrReportReplacesAnInputOrAnotherOutput) {
    VISTF_REQUIRE_SHARED(ct());
    const auto dir = test::scratch_dir();
    const auto presets = dir / "pv.json";
    std::filesystem::copy_file(test::corpus("tf/paraview_presets.json"), presets);
    const std::string before = test::slurp(presets);
    const std::string tf = q(presets.string() + ":Test Bone");
    // -o onto the file a FILE:NAME preset is read from.
    auto r = run_vistf("tf import " + tf + " -o " + q(presets));
    EXPECT_EQ(r.code, 2) << r.err;
    r = run_vistf("tf export " + tf + " --volume " + q(ct()) + " --to paraview -o " + q(presets));
    EXPECT_EQ(r.code, 2) << r.err;
    // --report onto an input or onto -o.
    r = run_vistf("tf export " + tf + " --volume " + q(ct()) + " --to vtk -o " + q(dir / "t.vti") + " --report " + q(presets));
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("--report"), std::string::npos) << r.err;
    r = run_vistf("tf export " + tf + " --volume " + q(ct()) + " --to niivue -o " + q(dir / "n.json") + " --report " + q(dir / "n.json"));
    EXPECT_EQ(r.code, 2) << r.err;
    r = run_vistf("render " + q(ct()) + " --tf " + q(auto_tf()) + " -o " + q(dir / "r.png") + " --report " + q(auto_tf()));
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(test::slurp(presets), before);
    EXPECT_FALSE(std::filesystem::exists(dir / "t.vti"));
    EXPECT_FALSE(std::filesystem::exists(dir / "n.json"));
    EXPECT_TRUE(test::read_json(auto_tf()).contains("rgba")) << "the TF is still a TF";
}

TEST(CliTf, ListsPresetsAndWarnsWhenATfMeetsDataItWasNotMadeFor) {
    VISTF_REQUIRE_SHARED(ct());
    const auto presets = test::shared_interop("slicer_presets.xml"), engine = test::shared_data("ct/engine.nii.gz");
    VISTF_REQUIRE_SHARED(presets);
    VISTF_REQUIRE_SHARED(engine);
    const auto dir = test::scratch_dir();
    auto r = run_vistf("tf list " + q(presets));
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 31) << r.out;
    EXPECT_NE(r.out.find("CT-Bone\n"), std::string::npos);
    // Slicer's HU preset on the 8-bit engine CT: said, not silent; and --tf-units does not apply.
    r = run_vistf("render " + q(engine) + " --tf " + q(presets.string() + ":CT-Bone") + " --tf-units range --size 32x32 -o " + q(dir / "e.png") +
                  " --report " + q(dir / "e.json"));
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("warning: the TF"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("was it made for other data?"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--tf-units applies to presets"), std::string::npos) << r.err;
    EXPECT_EQ(test::read_json(dir / "e.json")["warnings"].size(), 2u);
    // A built-in CT preset on MR names the presets made for it.
    const auto ch2 = std::filesystem::path("/usr/share/mricron/templates/ch2.nii.gz");
    if (std::filesystem::exists(ch2)) {
        r = run_vistf("render " + q(ch2) + " --tf ct-bone --size 32x32 -o " + q(dir / "m.png"));
        ASSERT_EQ(r.code, 0) << r.err;
        EXPECT_NE(r.err.find("preset ct-bone is made for CT"), std::string::npos) << r.err;
        EXPECT_NE(r.err.find("mr-brain, mr-head"), std::string::npos) << r.err;
    }
    // The right data: no warning.
    r = run_vistf("render " + q(ct()) + " --tf ct-bone --size 32x32 -o " + q(dir / "c.png"));
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
}

TEST(CliTf, TheTfFindsItsVolumeFromAnyFolderAndSaysWhenItIsGone) {
    VISTF_REQUIRE_SHARED(ct());
    const auto dir = test::scratch_dir();
    // auto-tf records its volume's absolute path: export from another folder finds it.
    const auto r = run_vistf("--quiet tf export " + q(auto_tf()) + " --to niivue -o " + q(dir / "n.json"), "cd / &&");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(test::slurp(dir / "n_apply.js").find("nv.setGradientOpacity("), std::string::npos) << "the exponent is in the script beside the colormap";
    auto moved = test::read_json(auto_tf());
    moved["provenance"]["input"] = (dir / "gone.nii.gz").string();
    std::ofstream(dir / "moved.json") << moved.dump();
    const auto gone = run_vistf("tf export " + q(dir / "moved.json") + " --to vtk -o " + q(dir / "t.vti"));
    EXPECT_EQ(gone.code, 2);
    EXPECT_NE(gone.err.find("gone.nii.gz, which is not there"), std::string::npos) << gone.err;
    const auto size = run_vistf("tf export " + q(auto_tf()) + " --to slicer-vp --vtk-size 64x64 -o " + q(dir / "t.vp"));
    EXPECT_EQ(size.code, 2);
    EXPECT_NE(size.err.find("--vtk-size applies to --to vtk only"), std::string::npos) << size.err;
}

TEST(CliTf, NoCommandsReportReplacesAFileItsCommandLineNames) {
    const auto dir = test::scratch_dir();
    const auto aoi = dir / "a.json";
    std::ofstream(aoi) << R"({"aois": []})";
    const std::string before = test::slurp(aoi);
    // attention aoi checks no outputs of its own; its --report is still refused over its input.
    const auto r = run_vistf("attention aoi --map " + q(dir / "m.png") + " --aoi " + q(aoi) + " --report " + q(aoi));
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("--report"), std::string::npos) << r.err;
    EXPECT_EQ(test::slurp(aoi), before);
    const auto info = run_vistf("info " + q(test::corpus("good/le.nii")) + " --report=" + q(test::corpus("good/le.nii")));
    EXPECT_EQ(info.code, 2) << info.err;
}
