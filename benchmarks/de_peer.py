#!/usr/bin/python3
"""A peer for quadtune's tuner: scipy's differential evolution on the same J, over seeds.

The problem is the single-scenario one: the thesis PID's 18 gains on `aerodrome`, the default
cost weights, bounds from `quadtune-sim --list-gains`, no limits. scipy evaluates J by flying
`quadtune-sim` through its command line (one process per evaluation), with

    J = ITAE/(T^2/2) + yaw ITAE/(T^2/2) + 1e-3 effort/T + 0.1 saturation     (docs/tuning.md)
    J = 1000 (2 - t_f/T)                                        for a run failing at t_f

on the square-root scale quadtune's tuner searches (g = lower + z^2 (upper - lower)), so that
both search the same landscape. Next to it quadtune's own back ends
(`quadtune-tune --scenario aerodrome --limits none --no-validate`) at each budget and seed.

DE (36 members, tol 0, no polish) flies whole generations and never stops early, so one run of
the largest budget passes through every smaller one: its best after the first b evaluations is
the best of a run of budget b with the same seed. Each seed is one DE run, read at every
budget. The table prints the median and range over the seeds. Printed, never asserted.

    benchmarks/de_peer.py [--budgets 400,1000,2000,10000] [--seeds 1,2,3] [--bin build/release]
                          [--optimizers default,cmaes] [--scale sqrt|linear]

Needs python3-scipy (Debian). One process per DE evaluation: its wall time is an upper bound of
the peer's speed; the best J at a budget is the figure to compare.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np
from scipy.optimize import differential_evolution


def run(cmd):
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout


class SimCost:
    """J of a gain vector, flown by quadtune-sim."""

    def __init__(self, sim, names, lower, upper, scale, workdir):
        self.sim, self.names, self.lower, self.upper = sim, names, lower, upper
        self.scale = scale
        self.gains_file = os.path.join(workdir, "gains.json")
        self.out_file = os.path.join(workdir, "sim.json")
        self.evaluations = 0
        self.best = float("inf")

    def gains(self, z):
        u = np.clip(z, 0.0, 1.0)
        if self.scale == "sqrt":
            u = u * u
        return self.lower + u * (self.upper - self.lower)

    def __call__(self, z):
        g = self.gains(z)
        with open(self.gains_file, "w") as f:
            json.dump({n: float(v) for n, v in zip(self.names, g)}, f)
        run([self.sim, "--gains", self.gains_file, "--scenario", "aerodrome", "--out",
             self.out_file])
        with open(self.out_file) as f:
            r = json.load(f)
        T = 50.0
        if r["failed"]:
            j = 1000.0 * (2.0 - min(max(r["failure_time_s"] / T, 0.0), 1.0))
        else:
            m = r["metrics"]
            j = (m["position"]["itae"] / (0.5 * T * T) + m["yaw"]["itae"] / (0.5 * T * T) +
                 1e-3 * m["effort_voltage"] / T + 0.1 * m["saturation_fraction"])
        self.evaluations += 1
        self.best = min(self.best, j)
        if self.evaluations in getattr(self, "marks", []):
            self.at[self.evaluations] = (self.best, time.monotonic() - self.t0)
        return j


def de_run(sim, names, lower, upper, budgets, seed, scale):
    """One DE run of the largest budget; its best J and wall time at each budget."""
    members = 2 * len(names)  # 36 for the PID
    with tempfile.TemporaryDirectory() as tmp:
        cost = SimCost(sim, names, lower, upper, scale, tmp)
        cost.marks = sorted(budgets)
        cost.at = {}
        cost.t0 = time.monotonic()
        differential_evolution(cost, [(0.0, 1.0)] * len(names), popsize=2,
                               maxiter=-(-max(budgets) // members), polish=False,
                               seed=seed, tol=0.0, init="latinhypercube")
        return cost.at


def quadtune_row(tune, optimizer, budget, seed):
    t0 = time.monotonic()
    cmd = [tune, "--scenario", "aerodrome", "--limits", "none", "--no-validate", "--max-evals",
           str(budget), "--seed", str(seed)]
    if optimizer != "default":
        cmd += ["--optimizer", optimizer]
    r = json.loads(run(cmd))
    return r["best"]["cost"], time.monotonic() - t0


def summary(values):
    v = sorted(values)
    return f"{statistics.median(v):8.4f} [{v[0]:.4f}-{v[-1]:.4f}]"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("--bin", default="build/release")
    ap.add_argument("--budgets", default="400,1000,2000,10000")
    ap.add_argument("--seeds", default="1,2,3")
    ap.add_argument("--optimizers", default="default")
    ap.add_argument("--scale", choices=["linear", "sqrt"], default="sqrt",
                    help="DE's variables: quadtune's square-root scale (default) or linear")
    a = ap.parse_args()
    sim = os.path.join(a.bin, "tools", "quadtune-sim")
    tune = os.path.join(a.bin, "tools", "quadtune-tune")
    listing = json.loads(run([sim, "--list-gains"]))["gains"]
    names = list(listing)
    lower = np.array([listing[n]["lower"] for n in names])
    upper = np.array([listing[n]["upper"] for n in names])
    budgets = [int(b) for b in a.budgets.split(",")]
    seeds = [int(s) for s in a.seeds.split(",")]
    print(f"Problem: thesis PID, {len(names)} gains, aerodrome, default weights, "
          f"seeds {a.seeds}; median [min-max] over the seeds")
    print(f"{'tuner':34s} {'budget':>7s} {'best J':>24s} {'wall [s]':>24s}")
    for opt in [o for o in a.optimizers.split(",") if o]:
        for budget in budgets:
            rows = [quadtune_row(tune, opt, budget, s) for s in seeds]
            print(f"{'quadtune ' + opt:34s} {budget:7d} {summary([r[0] for r in rows])} "
                  f"{summary([r[1] for r in rows])}")
            sys.stdout.flush()
    runs = [de_run(sim, names, lower, upper, budgets, s, a.scale) for s in seeds]
    for budget in budgets:
        print(f"{'scipy DE (36 members, ' + a.scale + ')':34s} {budget:7d} "
              f"{summary([r[budget][0] for r in runs])} {summary([r[budget][1] for r in runs])}")


if __name__ == "__main__":
    main()
