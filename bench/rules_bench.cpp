// Rule-enhanced TF, time. `learn_rules` end to end (attributes, local distributions, GA) on a
// volume with a label volume, median of N runs, and the GA alone for exactly 100 generations
// (the DEAP peer runs the same). --dump-samples writes the learning samples (one row per
// sample: the frequency interval of every group, then 1 for target) for bench/rules_ga_deap.py.
// Usage: rules_bench VOLUME LABELS [--slices 40,60,80] [--attributes LIST] [--repeats N]
//        [--dump-samples S.npy]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "compute/rules/rule_tf.hpp"
#include "engine/io/map_io.hpp"
#include "engine/io/volume_reader.hpp"

using namespace vistf;

namespace {

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0 : v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 3) {
        std::fprintf(stderr, "usage: rules_bench VOLUME LABELS [--slices LIST] [--attributes LIST] [--repeats N] [--dump-samples S.npy]\n");
        return 2;
    }
    RuleLearnParams p;
    std::string slices_text, dump;
    int repeats = 5;
    for (int i = 3; i + 1 < argc; i += 2) {
        const std::string a = argv[i], v = argv[i + 1];
        if (a == "--slices") slices_text = v;
        else if (a == "--attributes") p.attributes.attributes = parse_attributes(v);
        else if (a == "--repeats") repeats = std::stoi(v);
        else if (a == "--dump-samples") dump = v;
    }
    const Volume volume = io::read_volume(argv[1]);
    const Volume mask = io::read_volume(argv[2]);
    std::vector<std::uint8_t> truth(mask.voxel_count());
    for (std::size_t i = 0; i < truth.size(); ++i) truth[i] = mask.value(i) != 0;
    const auto slices = slices_text.empty() ? slices_through_target(truth, volume.dims, 2, argv[2]) : parse_slices(slices_text);
    const SliceLabels labels = labels_from_volume(mask, 2, slices, std::nullopt, argv[2]);
    const gpu::Context ctx(gpu::with_environment({}));

    std::vector<double> attributes, distributions, ga, total, ga100;
    LearnResult last;
    for (int r = 0; r < repeats; ++r) {
        last = learn_rules(ctx, volume, labels, p);
        attributes.push_back(last.timings_s.attributes);
        distributions.push_back(last.timings_s.distributions);
        ga.push_back(last.timings_s.ga);
        total.push_back(last.timings_s.total);
    }
    // The GA alone, exactly 100 generations, on the same samples.
    const RuleVolume rv = rule_volume(ctx, volume, p.background, p.attributes, p.frequency.value_bins, Progress::none());
    std::vector<std::uint32_t> samples;
    std::vector<std::uint8_t> target;
    for (const auto i : slice_voxels(volume.dims, 2, slices))
        if (labels.target[i] || !rv.background.mask[i]) {
            samples.push_back(i);
            target.push_back(labels.target[i]);
        }
    const BinnedVolume binned{volume.dims, static_cast<int>(p.attributes.attributes.size()), &rv.bins};
    const Signatures sig = local_signatures_gpu(ctx, binned, samples, p.frequency);
    const RuleSpace space{p.attributes.attributes, p.frequency.value_bins, p.frequency.frequency_bins};
    const RuleFitness fitness(space, sig, target);
    GaParams fixed = p.ga;
    fixed.stall = 100000;
    fixed.max_generations = 100;
    const double fitness_all = fitness(std::vector<std::uint8_t>(fitness.candidates().size(), 1));  // the peer prints the same
    double fitness100 = 0;
    for (int r = 0; r < repeats; ++r) {
        const auto t = std::chrono::steady_clock::now();
        const GaResult g = run_ga(fitness, fixed);
        ga100.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count());
        fitness100 = g.best_fitness;
    }
    if (!dump.empty()) {
        io::Map2D m{sig.groups + 1, static_cast<int>(target.size()), {}};
        for (std::size_t r = 0; r < target.size(); ++r) {
            for (int g = 0; g < sig.groups; ++g) m.values.push_back(sig.row(r)[g]);
            m.values.push_back(target[r]);
        }
        io::write_npy(dump, m);
    }
    nlohmann::json j = {{"volume", argv[1]},
                        {"device", ctx.device_name()},
                        {"slices", slices},
                        {"repeats", repeats},
                        {"samples", target.size()},
                        {"candidates", last.candidates},
                        {"groups", sig.groups},
                        {"frequency_bins", p.frequency.frequency_bins},
                        {"generations", last.ga.generations},
                        {"best_fitness", last.ga.best_fitness},
                        {"median_s", {{"attributes", median(attributes)}, {"local_distributions", median(distributions)}, {"ga", median(ga)}, {"learn_total", median(total)}}},
                        {"ga_100_generations_s", median(ga100)},
                        {"ga_100_generations_fitness", fitness100},
                        {"fitness_of_all_candidates", fitness_all}};
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
}
