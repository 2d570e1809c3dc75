#!/usr/bin/python3
"""A peer for quadtune's tuner (issue 10, item 5): scipy's differential evolution on the same J.

The problem is issue 4's single-scenario one: the thesis PID's 18 gains on `aerodrome`, the
default cost weights, scaled bounds from `quadtune-sim --list-gains`. scipy evaluates J by
flying `quadtune-sim` through its command line (one process per evaluation), with

    J = ITAE/(T^2/2) + yaw ITAE/(T^2/2) + 1e-3 effort/T + 0.1 saturation     (README "Tuning")
    J = 1000 (2 - t_f/T)                                        for a run failing at t_f

Next to it the same problem is tuned by quadtune's own back ends (`quadtune-tune --scenario
aerodrome --limits none --no-validate`). The table shows best J, evaluations and wall time at
each budget. Printed, never asserted.

    benchmarks/de_peer.py [--budgets 400,2000] [--bin build/release] [--seed 1]
                          [--optimizers nlopt:LN_BOBYQA,nlopt:GN_CRS2_LM] [--scale linear]

Needs python3-scipy (Debian). A 2000-evaluation DE run takes about two minutes here, most of
it in process start-up and JSON, so its wall time is an upper bound of the peer's speed; the
best J at a budget is the figure to compare.
"""
import argparse
import json
import os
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
        return j


def de_row(sim, names, lower, upper, budget, seed, scale):
    with tempfile.TemporaryDirectory() as tmp:
        cost = SimCost(sim, names, lower, upper, scale, tmp)
        members = 2 * len(names)  # 36 for the PID, as in the measurement
        t0 = time.monotonic()
        differential_evolution(cost, [(0.0, 1.0)] * len(names), popsize=2,
                               maxiter=max(1, budget // members - 1), polish=False, seed=seed,
                               tol=0.0, init="latinhypercube")
        return cost.best, cost.evaluations, time.monotonic() - t0


def quadtune_row(tune, optimizer, budget, seed):
    t0 = time.monotonic()
    out = run([tune, "--scenario", "aerodrome", "--limits", "none", "--no-validate",
               "--optimizer", optimizer, "--max-evals", str(budget), "--seed", str(seed)])
    wall = time.monotonic() - t0
    r = json.loads(out)
    return r["best"]["cost"], r["evaluations"], wall, r["termination"]["reason"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", default="build/release")
    ap.add_argument("--budgets", default="400,2000")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--optimizers", default="nlopt:LN_BOBYQA,nlopt:LN_SBPLX,nlopt:GN_CRS2_LM,"
                                            "nlopt:GN_ESCH,nlopt:G_MLSL_LDS")
    ap.add_argument("--scale", choices=["linear", "sqrt"], default="linear",
                    help="DE's variables: linear in the gain (as in issue 10) or quadtune's sqrt")
    a = ap.parse_args()
    sim = os.path.join(a.bin, "tools", "quadtune-sim")
    tune = os.path.join(a.bin, "tools", "quadtune-tune")
    listing = json.loads(run([sim, "--list-gains"]))["gains"]
    names = list(listing)
    lower = np.array([listing[n]["lower"] for n in names])
    upper = np.array([listing[n]["upper"] for n in names])
    print(f"Problem: thesis PID, {len(names)} gains, aerodrome, default weights, seed {a.seed}")
    print(f"{'tuner':34s} {'budget':>7s} {'best J':>9s} {'evals':>6s} {'wall [s]':>9s}  end")
    for budget in [int(b) for b in a.budgets.split(",")]:
        for opt in a.optimizers.split(","):
            j, n, wall, why = quadtune_row(tune, opt, budget, a.seed)
            print(f"{'quadtune ' + opt:34s} {budget:7d} {j:9.4f} {n:6d} {wall:9.1f}  {why}")
        j, n, wall = de_row(sim, names, lower, upper, budget, a.seed, a.scale)
        print(f"{'scipy DE (36 members, ' + a.scale + ')':34s} {budget:7d} {j:9.4f} {n:6d} "
              f"{wall:9.1f}  budget")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
