"""Evolve bl4ck's genome with a genetic algorithm against the standard bots.

    tournament train bl4ck --population 12 --generations 8 --seed 1
    python -m robozoo.bots.community.train bl4ck --help

Genes live in [0, 1] and are mapped onto the ranges in ``robozoo.bots.community.bl4ck.GENES``. Each
generation every genome fights every opponent for --rounds rounds (all genomes meet the same
battle seeds, so they are compared fairly); fitness is the mean share of the battle score. The
next generation keeps the --elite best, and fills up with children of tournament-selected
parents (blend crossover, Gaussian mutation). Writes the best genome to --out and the curve
(best and mean fitness per generation) to <curve-dir>/bl4ck-curve.{csv,png}.
"""
from __future__ import annotations

import argparse
import json
import random

from robozoo.bots.battle import run_battle
from robozoo.bots.community.bl4ck.bot import GENES, PARAMS_FILE, Bl4ck, load_genome
from robozoo.bots.community.training import (Curve, TrainError, add_common_flags, check_positive, parse_opponents,
                                     progress, run_trainer, score_share)

FIELDS = ("generation", "best_fitness", "mean_fitness", "worst_fitness", *GENES)


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="tournament train bl4ck", description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    g = p.add_argument_group("genetic algorithm")
    g.add_argument("--population", type=int, default=12, help="genomes per generation")
    g.add_argument("--generations", type=int, default=8, help="generations to evolve")
    g.add_argument("--rounds", type=int, default=2, help="rounds per evaluation battle")
    g.add_argument("--elite", type=int, default=2, help="best genomes copied unchanged")
    g.add_argument("--tournament-size", type=int, default=3, help="genomes drawn per parent selection")
    g.add_argument("--crossover-alpha", type=float, default=0.3, help="BLX-alpha blend range")
    g.add_argument("--mutation-rate", type=float, default=0.25, help="chance each gene mutates")
    g.add_argument("--mutation-sigma", type=float, default=0.15, help="mutation step (genes in [0, 1])")
    add_common_flags(p, "bl4ck", PARAMS_FILE)
    return p


def decode(unit: list[float]) -> dict[str, float]:
    return {k: lo + u * (hi - lo) for u, (k, (lo, hi)) in zip(unit, GENES.items())}


def encode(genome: dict[str, float]) -> list[float]:
    return [min(1.0, max(0.0, (genome[k] - lo) / (hi - lo))) for k, (lo, hi) in GENES.items()]


def fitness(unit: list[float], opponents: list[str], rounds: int, seed: int) -> float:
    """Mean score share of a genome over one battle against each opponent."""
    bot = type("bl4ck", (Bl4ck,), {"genome": decode(unit)})
    shares = [score_share(run_battle([bot, opp], rounds=rounds, seed=seed + j), "bl4ck")[0]
              for j, opp in enumerate(opponents)]
    return sum(shares) / len(shares)


def child(pop: list[list[float]], fit: list[float], a: argparse.Namespace, rng: random.Random) -> list[float]:
    def pick() -> list[float]:
        best = max(rng.sample(range(len(pop)), min(a.tournament_size, len(pop))), key=lambda i: fit[i])
        return pop[best]
    p1, p2 = pick(), pick()
    out = []
    for x, y in zip(p1, p2):
        lo, hi = min(x, y), max(x, y)
        span = (hi - lo) * a.crossover_alpha
        v = rng.uniform(lo - span, hi + span)
        if rng.random() < a.mutation_rate:
            v += rng.gauss(0.0, a.mutation_sigma)
        out.append(min(1.0, max(0.0, v)))
    return out


def next_generation(pop: list[list[float]], fit: list[float], a: argparse.Namespace,
                    rng: random.Random) -> list[list[float]]:
    """The --elite best unchanged, then children of tournament-selected parents."""
    order = sorted(range(len(pop)), key=lambda i: -fit[i])
    return [pop[i] for i in order[:a.elite]] + [child(pop, fit, a, rng) for _ in range(len(pop) - a.elite)]


def train(a: argparse.Namespace) -> dict[str, float]:
    """Evolve; returns the best genome (also written to ``a.out``)."""
    check_positive(population=a.population, generations=a.generations, rounds=a.rounds,
                   tournament_size=a.tournament_size)
    if not 0 <= a.elite <= a.population:
        raise TrainError(f"--elite must be between 0 and --population ({a.population}), got {a.elite}")
    opponents = parse_opponents(a.opponents)
    rng = random.Random(a.seed)
    pop = [[rng.random() for _ in GENES] for _ in range(a.population)]
    if a.resume:
        pop[0] = encode(load_genome(a.out))
    curve = Curve(a.curve_dir, "bl4ck", FIELDS)
    best_unit, best_fit = pop[0], -1.0
    with progress(a.no_progress) as bar:
        task = bar.add_task("bl4ck", total=a.generations * a.population, info="")
        for gen in range(a.generations):
            seed = a.seed * 100000 + gen * len(opponents)
            fit = []
            for unit in pop:
                fit.append(fitness(unit, opponents, a.rounds, seed))
                bar.update(task, advance=1, info=f"gen {gen + 1} best {max(fit):.3f}")
            order = sorted(range(len(pop)), key=lambda i: -fit[i])
            if fit[order[0]] >= best_fit:
                best_unit, best_fit = pop[order[0]], fit[order[0]]
            curve.add(generation=gen + 1, best_fitness=fit[order[0]], mean_fitness=sum(fit) / len(fit),
                      worst_fitness=fit[order[-1]], **decode(pop[order[0]]))
            if gen + 1 < a.generations:
                pop = next_generation(pop, fit, a, rng)
    genome = {k: round(v, 4) for k, v in decode(best_unit).items()}
    a.out.parent.mkdir(parents=True, exist_ok=True)
    a.out.write_text(json.dumps({"genes": genome, "fitness": round(best_fit, 4), "generations": a.generations,
                                 "population": a.population, "rounds": a.rounds, "seed": a.seed,
                                 "opponents": opponents}, indent=1) + "\n")
    curve.plot("generation", ["best_fitness", "mean_fitness"], "bl4ck: genetic algorithm against the standard bots",
               ylabel="fitness (mean share of the battle score)")
    return genome


def main(argv: list[str] | None = None) -> int:
    """``tournament train bl4ck [flags]``; returns the exit code."""
    return run_trainer("bl4ck", build_parser, train, argv)


if __name__ == "__main__":
    raise SystemExit(main())
