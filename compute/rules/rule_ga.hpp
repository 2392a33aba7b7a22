#pragma once
// Rule selection by a genetic algorithm (Wang, Chapter 5), on the host. A genotype is one bit
// per candidate rule (the rules at least one target sample satisfies). Fitness, eq. 5.2, with
// n_s(v) the number of selected rules sample v satisfies and v predicted "target" when n_s > 0:
//   F = sum_TP n_s / (sum_TP n_s + sum_FP n_s) + |TN| / (|TN| + |FN|) - |FN| / |P| - |FP| / |N|
// (a ratio whose denominator is 0 counts 0), at most 2. The sums over TP and FP are the
// selected rules' target and non-target counts added up; |TN|, |FN|, |FP| come from the OR of
// the selected rules' sample bitsets, so one evaluation is one pass over a few kB per rule.
//
// The GA: population mu = 100 of seeded random genotypes (each bit set with probability
// `initial_density`); per generation lambda = 100 children from parents drawn by tournament
// (size 3, fitter ones favoured), paired children swap a two-point segment with probability
// `crossover` (0.3), each child is mutated with probability `mutation` (0.1) by flipping each
// bit with probability 1 / L (at least one bit); the mu fittest of parents and children survive
// (elitist, ties to the older). Stops when the best fitness is unchanged for `stall`
// generations (30) or after `max_generations`.
#include <cstdint>
#include <vector>

#include "compute/rules/rules.hpp"
#include "engine/util/progress.hpp"

namespace vistf {

struct Confusion {
    std::size_t tp = 0, fp = 0, tn = 0, fn = 0;
    double sum_tp = 0, sum_fp = 0;  ///< sums of n_s over TP and FP samples
};
/// Eq. 5.2 from a confusion table, P = tp + fn, N = tn + fp.
double rule_fitness(const Confusion& c);

/// The learning problem: candidates and their sample bitsets.
class RuleFitness {
public:
    /// `target[r]` = 1 for target samples, 0 for the others; both kinds must occur.
    RuleFitness(const RuleSpace& space, const Signatures& samples, const std::vector<std::uint8_t>& target);
    const RuleSpace& space() const { return space_; }
    /// Candidate rule indices, ascending: the genotype's bits in order.
    const std::vector<int>& candidates() const { return candidates_; }
    std::size_t targets() const { return targets_; }
    std::size_t others() const { return others_; }
    Confusion confusion(const std::vector<std::uint8_t>& genotype) const;
    double operator()(const std::vector<std::uint8_t>& genotype) const { return rule_fitness(confusion(genotype)); }
    std::vector<Rule> rules(const std::vector<std::uint8_t>& genotype) const;

private:
    RuleSpace space_;
    std::vector<int> candidates_;
    std::size_t targets_ = 0, others_ = 0, target_words_ = 0, other_words_ = 0;
    std::vector<std::uint64_t> target_bits_, other_bits_;  ///< per candidate, words over targets / others
    std::vector<double> target_count_, other_count_;      ///< per candidate
};

/// Eq. 5.2 evaluated literally, sample by sample (the tests' check of RuleFitness).
Confusion confusion_direct(const RuleSpace& space, const Signatures& samples, const std::vector<std::uint8_t>& target, const std::vector<Rule>& rules);

struct GaParams {
    int population = 100;
    double crossover = 0.3, mutation = 0.1;
    int tournament = 3;
    double initial_density = 0.5;
    int stall = 30;
    int max_generations = 1000;
    std::uint64_t seed = 0;
};
/// Throws InvalidParameter naming the option out of range.
void validate(const GaParams& params);

struct GaResult {
    std::vector<std::uint8_t> best;    ///< genotype over RuleFitness::candidates()
    double best_fitness = 0;
    std::vector<double> fitness_curve; ///< best fitness after each generation (index 0: the initial population)
    std::vector<double> mean_curve;    ///< mean fitness of the population, likewise
    int generations = 0;
    std::size_t evaluations = 0;
};

/// Reports "ga" per generation (as a fraction of max_generations); checks cancellation.
GaResult run_ga(const RuleFitness& fitness, const GaParams& params, const Progress& progress = Progress::none());

}  // namespace vistf
