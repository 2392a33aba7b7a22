#!/usr/bin/env python3
"""The rule-selection GA of vistf's rule-enhanced TF in DEAP (Debian's python3-deap), with the
same fitness (eq. 5.2, NumPy over the samples), population 100, tournament 3, two-point
crossover 0.3, mutation 0.1 (each bit flipped with probability 1/L), (mu + lambda) elitist
survivors, for exactly 100 generations. Reads the samples bench/rules_bench dumps.

usage: rules_ga_deap.py SAMPLES.npy [--repeats N]
"""
import argparse
import json
import random
import time

import numpy as np
from deap import base, creator, tools


def load(path):
    a = np.load(path)
    sig = a[:, :-1].astype(np.int32)
    target = a[:, -1] > 0.5
    return sig, target


def candidates(sig, target):
    groups = sig.shape[1]
    rules = []
    for g in range(groups):
        for f in np.unique(sig[target, g]):
            rules.append((g, int(f)))
    return rules


def make_fitness(sig, target, rules):
    m = np.stack([sig[:, g] == f for g, f in rules], axis=1).astype(np.float32)  # samples x rules
    p, n = target.sum(), (~target).sum()

    def fitness(bits):
        ns = m @ np.asarray(bits, dtype=np.float32)
        pred = ns > 0
        tp, fp = pred & target, pred & ~target
        sum_tp, sum_fp = ns[tp].sum(), ns[fp].sum()
        n_tp, n_fp = tp.sum(), fp.sum()
        n_fn, n_tn = p - n_tp, n - n_fp
        a = sum_tp / (sum_tp + sum_fp) if sum_tp + sum_fp > 0 else 0.0
        b = n_tn / (n_tn + n_fn) if n_tn + n_fn > 0 else 0.0
        return (float(a + b - n_fn / p - n_fp / n),)

    return fitness


def run(fitness, length, seed, generations=100, mu=100):
    random.seed(seed)
    if not hasattr(creator, "FitnessMax"):
        creator.create("FitnessMax", base.Fitness, weights=(1.0,))
        creator.create("Individual", list, fitness=creator.FitnessMax)
    tb = base.Toolbox()
    tb.register("bit", lambda: int(random.random() < 0.5))
    tb.register("individual", tools.initRepeat, creator.Individual, tb.bit, length)
    tb.register("population", tools.initRepeat, list, tb.individual)
    tb.register("evaluate", fitness)
    tb.register("mate", tools.cxTwoPoint)
    tb.register("mutate", tools.mutFlipBit, indpb=1.0 / length)
    tb.register("select", tools.selTournament, tournsize=3)
    pop = tb.population(n=mu)
    for ind in pop:
        ind.fitness.values = tb.evaluate(ind)
    for _ in range(generations):
        offspring = [tb.clone(ind) for ind in tb.select(pop, mu)]
        for a, b in zip(offspring[::2], offspring[1::2]):
            if random.random() < 0.3:
                tb.mate(a, b)
                del a.fitness.values, b.fitness.values
        for ind in offspring:
            if random.random() < 0.1:
                tb.mutate(ind)
                del ind.fitness.values
        for ind in offspring:
            if not ind.fitness.valid:
                ind.fitness.values = tb.evaluate(ind)
        pop = tools.selBest(pop + offspring, mu)
    return max(ind.fitness.values[0] for ind in pop)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("samples")
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    sig, target = load(args.samples)
    rules = candidates(sig, target)
    fitness = make_fitness(sig, target, rules)
    times, best = [], 0.0
    for r in range(args.repeats):
        t = time.perf_counter()
        best = run(fitness, len(rules), seed=r)
        times.append(time.perf_counter() - t)
    print(json.dumps({"peer": "DEAP " + __import__("deap").__version__ + " + NumPy " + np.__version__,
                      "samples": int(len(target)), "candidates": len(rules),
                      "fitness_of_all_candidates": fitness([1] * len(rules))[0],
                      "ga_100_generations_s": float(np.median(times)), "best_fitness": best}, indent=2))


if __name__ == "__main__":
    main()
