#include "compute/rules/rule_ga.hpp"

#include <algorithm>
#include <bit>
#include <numeric>

#include "engine/util/errors.hpp"
#include "engine/util/parallel.hpp"

namespace vistf {

namespace {

// SplitMix64: a small seeded generator whose stream is the same on every platform.
struct Random {
    std::uint64_t state;
    std::uint64_t next() {
        std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    }
    double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
    std::size_t below(std::size_t n) { return std::min(n - 1, static_cast<std::size_t>(uniform() * static_cast<double>(n))); }
};

double ratio(double a, double b) { return b > 0 ? a / b : 0.0; }

struct Individual {
    std::vector<std::uint8_t> bits;
    double fitness = 0;
    bool stale = true;
};

}  // namespace

double rule_fitness(const Confusion& c) {
    const double p = static_cast<double>(c.tp + c.fn), n = static_cast<double>(c.tn + c.fp);
    return ratio(c.sum_tp, c.sum_tp + c.sum_fp) + ratio(static_cast<double>(c.tn), static_cast<double>(c.tn + c.fn)) - ratio(static_cast<double>(c.fn), p) -
           ratio(static_cast<double>(c.fp), n);
}

RuleFitness::RuleFitness(const RuleSpace& space, const Signatures& samples, const std::vector<std::uint8_t>& target) : space_(space) {
    const std::size_t rows = target.size();
    if (samples.groups != space.groups() || samples.intervals.size() != rows * static_cast<std::size_t>(samples.groups))
        throw std::invalid_argument("RuleFitness: signatures do not match the rule space");
    std::vector<std::uint32_t> index(rows);  // position among targets or among others
    for (std::size_t r = 0; r < rows; ++r) index[r] = static_cast<std::uint32_t>(target[r] ? targets_++ : others_++);
    if (targets_ == 0) throw InputError("the labelled slices hold no target voxel");
    if (others_ == 0) throw InputError("the labelled slices hold no non-target voxel outside the background");
    // Candidates: rules some target sample satisfies.
    const int rules = space.rule_count();
    std::vector<std::uint8_t> hit(static_cast<std::size_t>(rules), 0);
    for (std::size_t r = 0; r < rows; ++r)
        if (target[r])
            for (int g = 0; g < space.groups(); ++g) hit[static_cast<std::size_t>(g * space.frequency_bins + samples.row(r)[g])] = 1;
    std::vector<int> slot(static_cast<std::size_t>(rules), -1);
    for (int k = 0; k < rules; ++k)
        if (hit[static_cast<std::size_t>(k)]) {
            slot[static_cast<std::size_t>(k)] = static_cast<int>(candidates_.size());
            candidates_.push_back(k);
        }
    target_words_ = (targets_ + 63) / 64;
    other_words_ = (others_ + 63) / 64;
    target_bits_.assign(candidates_.size() * target_words_, 0);
    other_bits_.assign(candidates_.size() * other_words_, 0);
    target_count_.assign(candidates_.size(), 0);
    other_count_.assign(candidates_.size(), 0);
    for (std::size_t r = 0; r < rows; ++r)
        for (int g = 0; g < space.groups(); ++g) {
            const int c = slot[static_cast<std::size_t>(g * space.frequency_bins + samples.row(r)[g])];
            if (c < 0) continue;
            const std::size_t i = index[r];
            if (target[r]) {
                target_bits_[static_cast<std::size_t>(c) * target_words_ + i / 64] |= 1ull << (i % 64);
                target_count_[static_cast<std::size_t>(c)] += 1;
            } else {
                other_bits_[static_cast<std::size_t>(c) * other_words_ + i / 64] |= 1ull << (i % 64);
                other_count_[static_cast<std::size_t>(c)] += 1;
            }
        }
}

Confusion RuleFitness::confusion(const std::vector<std::uint8_t>& genotype) const {
    if (genotype.size() != candidates_.size()) throw std::invalid_argument("RuleFitness: genotype length");
    Confusion c;
    std::vector<std::uint64_t> cover_t(target_words_, 0), cover_o(other_words_, 0);
    for (std::size_t k = 0; k < genotype.size(); ++k) {
        if (!genotype[k]) continue;
        c.sum_tp += target_count_[k];
        c.sum_fp += other_count_[k];
        const std::uint64_t* t = target_bits_.data() + k * target_words_;
        const std::uint64_t* o = other_bits_.data() + k * other_words_;
        for (std::size_t w = 0; w < target_words_; ++w) cover_t[w] |= t[w];
        for (std::size_t w = 0; w < other_words_; ++w) cover_o[w] |= o[w];
    }
    for (const auto w : cover_t) c.tp += static_cast<std::size_t>(std::popcount(w));
    for (const auto w : cover_o) c.fp += static_cast<std::size_t>(std::popcount(w));
    c.fn = targets_ - c.tp;
    c.tn = others_ - c.fp;
    return c;
}

std::vector<Rule> RuleFitness::rules(const std::vector<std::uint8_t>& genotype) const {
    std::vector<Rule> out;
    for (std::size_t k = 0; k < genotype.size(); ++k)
        if (genotype[k]) out.push_back(rule_at(space_, candidates_[k]));
    return out;
}

Confusion confusion_direct(const RuleSpace& space, const Signatures& samples, const std::vector<std::uint8_t>& target, const std::vector<Rule>& rules) {
    Confusion c;
    for (std::size_t r = 0; r < target.size(); ++r) {
        const int ns = satisfied_rules(space, samples.row(r), rules);
        if (target[r]) {
            if (ns > 0) {
                ++c.tp;
                c.sum_tp += ns;
            } else {
                ++c.fn;
            }
        } else if (ns > 0) {
            ++c.fp;
            c.sum_fp += ns;
        } else {
            ++c.tn;
        }
    }
    return c;
}

void validate(const GaParams& p) {
    if (p.population < 2 || p.population > 10000) throw InvalidParameter("population", p.population, "2..10000");
    if (!(p.crossover >= 0 && p.crossover <= 1)) throw InvalidParameter("crossover", p.crossover, "[0, 1]");
    if (!(p.mutation >= 0 && p.mutation <= 1)) throw InvalidParameter("mutation", p.mutation, "[0, 1]");
    if (p.tournament < 1 || p.tournament > p.population) throw InvalidParameter("tournament", p.tournament, "1..population");
    if (!(p.initial_density > 0 && p.initial_density <= 1)) throw InvalidParameter("initial-density", p.initial_density, "(0, 1]");
    if (p.stall < 1 || p.stall > 100000) throw InvalidParameter("stall", p.stall, "1..100000");
    if (p.max_generations < 1 || p.max_generations > 1000000) throw InvalidParameter("generations", p.max_generations, "1..1000000");
}

GaResult run_ga(const RuleFitness& fitness, const GaParams& p, const Progress& progress) {
    validate(p);
    const std::size_t L = fitness.candidates().size(), mu = static_cast<std::size_t>(p.population);
    GaResult result;
    if (L == 0) throw InputError("no rule is satisfied by a target voxel of the labelled slices");
    Random rng{p.seed};
    auto evaluate = [&](std::vector<Individual>& group) {
        std::vector<std::size_t> todo;
        for (std::size_t i = 0; i < group.size(); ++i)
            if (group[i].stale) todo.push_back(i);
        parallel_ranges(todo.size(), [&](std::size_t b, std::size_t e) {
            for (std::size_t k = b; k < e; ++k) {
                group[todo[k]].fitness = fitness(group[todo[k]].bits);
                group[todo[k]].stale = false;
            }
        });
        result.evaluations += todo.size();
    };
    std::vector<Individual> population(mu);
    for (auto& ind : population) {
        ind.bits.resize(L);
        for (auto& b : ind.bits) b = rng.uniform() < p.initial_density;
    }
    evaluate(population);
    auto by_fitness = [](const Individual& a, const Individual& b) { return a.fitness > b.fitness; };
    std::stable_sort(population.begin(), population.end(), by_fitness);
    auto mean = [](const std::vector<Individual>& g) {
        double s = 0;
        for (const auto& i : g) s += i.fitness;
        return s / static_cast<double>(g.size());
    };
    result.fitness_curve.push_back(population[0].fitness);
    result.mean_curve.push_back(mean(population));
    auto tournament = [&]() -> const Individual& {
        std::size_t best = rng.below(mu);
        for (int k = 1; k < p.tournament; ++k) best = std::min(best, rng.below(mu));  // sorted: a lower index is fitter
        return population[best];
    };
    int unchanged = 0;
    while (result.generations < p.max_generations && unchanged < p.stall) {
        progress.throw_if_cancelled("rule selection");
        std::vector<Individual> children;
        children.reserve(mu + 1);
        while (children.size() < mu) {
            Individual a = tournament(), b = tournament();
            a.stale = b.stale = false;
            if (rng.uniform() < p.crossover && L > 1) {
                std::size_t i = rng.below(L), j = rng.below(L);
                if (i > j) std::swap(i, j);
                for (std::size_t k = i; k <= j; ++k) std::swap(a.bits[k], b.bits[k]);
                a.stale = b.stale = true;
            }
            for (Individual* c : {&a, &b}) {
                if (rng.uniform() >= p.mutation) continue;
                bool flipped = false;
                for (auto& bit : c->bits)
                    if (rng.uniform() < 1.0 / static_cast<double>(L)) {
                        bit ^= 1;
                        flipped = true;
                    }
                if (!flipped) c->bits[rng.below(L)] ^= 1;
                c->stale = true;
            }
            children.push_back(std::move(a));
            if (children.size() < mu) children.push_back(std::move(b));
        }
        evaluate(children);
        const double previous = population[0].fitness;
        population.insert(population.end(), std::make_move_iterator(children.begin()), std::make_move_iterator(children.end()));
        std::stable_sort(population.begin(), population.end(), by_fitness);
        population.resize(mu);
        ++result.generations;
        result.fitness_curve.push_back(population[0].fitness);
        result.mean_curve.push_back(mean(population));
        unchanged = population[0].fitness > previous ? 0 : unchanged + 1;
        progress.report("ga", static_cast<double>(result.generations) / p.max_generations);
    }
    progress.report("ga", 1);
    result.best = population[0].bits;
    result.best_fitness = population[0].fitness;
    return result;
}

}  // namespace vistf
