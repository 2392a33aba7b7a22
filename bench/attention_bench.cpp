// Attention-analysis timings on an 800 x 600 stimulus (OSIE 1001): Itti-Koch saliency, the
// deterministic metrics (AUC-Judd, NSS, CC, SIM, KL, IG) and a fixation map of 15 subjects.
// Prints one JSON object (medians over repeats, and the metric values so that the NumPy
// peer can be checked against them). Usage: attention_bench OSIE_DIR [REPEATS]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "compute/attention/fixation_map.hpp"
#include "compute/attention/image_files.hpp"
#include "compute/attention/itti_koch.hpp"
#include "compute/attention/saliency_metrics.hpp"
#include "engine/io/fixation_csv.hpp"

using namespace vistf::attention;
using Clock = std::chrono::steady_clock;

namespace {

template <class F>
std::vector<double> time_runs(int repeats, F&& f) {
    f();  // warm-up
    std::vector<double> t;
    for (int i = 0; i < repeats; ++i) {
        const auto a = Clock::now();
        f();
        t.push_back(std::chrono::duration<double>(Clock::now() - a).count());
    }
    return t;
}

nlohmann::json summary(std::vector<double> t) {
    std::sort(t.begin(), t.end());
    return {{"median_s", t[t.size() / 2]}, {"min_s", t.front()}, {"max_s", t.back()}, {"runs", t.size()}};
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: attention_bench OSIE_DIR [REPEATS]\n");
        return 2;
    }
    const std::string dir = argv[1];
    const int repeats = argc > 2 ? std::atoi(argv[2]) : 15;
    const RgbImage image = read_rgb_image(dir + "/1001.jpg");
    const auto rec = vistf::io::read_fixation_csv(dir + "/osie_fixations_1001-1011.csv");
    SelectionOptions opt;
    opt.stimulus = "1001.jpg";
    const SelectedFixations sel = select_fixations({rec}, image.width, image.height, opt);
    const Map fixated = binary_fixation_map(sel);
    const Map fc = read_grey_map(dir + "/osie1001_fixmap_fc8.png");
    const Map sal = read_grey_map(dir + "/osie1001_gbvs_ittikochmap_resized16.png");
    const Map baseline = read_grey_map(dir + "/osie1001_cv_spectralresidual16.png");

    nlohmann::json out;
    out["image"] = {image.width, image.height};
    out["itti_koch"] = summary(time_runs(repeats, [&] { itti_koch(image); }));
    nlohmann::json values;
    out["metrics"] = summary(time_runs(repeats, [&] {
        values = {{"auc_judd", auc_judd(sal, fixated)}, {"nss", nss(sal, fixated)},         {"cc", cc(sal, fc)},
                  {"sim", sim(sal, fc)},               {"kl", kl_divergence(sal, fc)}, {"ig", information_gain(sal, fixated, baseline)}};
    }));
    out["metric_values"] = values;
    Map m;
    out["fixation_map"] = summary(time_runs(repeats, [&] {
        const auto s = select_fixations({rec}, image.width, image.height, opt);
        m = fixation_map(s);
    }));
    out["fixation_map_mean"] = mean(m);
    std::printf("%s\n", out.dump(2).c_str());
}
