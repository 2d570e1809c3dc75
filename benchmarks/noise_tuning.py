#!/usr/bin/python3
"""What tuning with sensor noise changes: the x500 tuned with its sensing on and with it off.

For each seed, the same tuning (default limits, training scenarios and cost weights) twice, at
the same budget and seed: once on the `x500` preset (gyro, position and velocity noise on),
once on the x500 with every noise figure 0 (filters, holds and delays kept). Both gain sets
are then flown on the noisy x500 (the quiet-tuned gains as the start of a 1-evaluation run,
which flies them as given), so the two are compared where they would fly. Printed per seed,
then the medians and ranges over the seeds:

  - the D gains (`*.kd`) lower with noise on, of how many;
  - `command_jitter` (docs/tuning.md), the mean over the training scenarios, noise-tuned over
    quiet-tuned;
  - position ITAE summed over the training scenarios, noise-tuned against quiet-tuned.

    benchmarks/noise_tuning.py [--seeds 1,2,3,4,5] [--evals 2000] [--optimizer cmaes]
                               [--bin build/release]

Printed, never asserted.
"""
import argparse
import json
import os
import statistics
import subprocess
import tempfile

QUIET = {"base": "x500", "sensing": {"gyro_noise_density": 0, "gyro_bias_walk": 0,
                                     "position_noise_m": 0, "velocity_noise_m_s": 0}}


def tune(tool, vehicle, out, seed, evals, optimizer, gains=None):
    cmd = [tool, "--vehicle", vehicle, "--seed", str(seed), "--no-validate", "--out", out]
    cmd += ["--gains", gains, "--max-evals", "1"] if gains else \
        ["--optimizer", optimizer, "--max-evals", str(evals)]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(out) as f:
        return json.load(f)


def figures(point):
    cases = point["robust"]["cases"]
    itae = sum(m["metrics"]["position"]["itae"] for m in point["metrics"].values())
    jitter = statistics.mean(c["command_jitter"] for c in cases)
    kd = {k: v for k, v in point["gains"].items() if k.endswith(".kd")}
    return itae, jitter, kd


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", default="1,2,3,4,5")
    ap.add_argument("--evals", type=int, default=2000)
    ap.add_argument("--optimizer", default="cmaes")
    ap.add_argument("--bin", default="build/release")
    a = ap.parse_args()
    tool = os.path.join(a.bin, "tools", "quadtune-tune")
    rows = []
    with tempfile.TemporaryDirectory() as d:
        quiet = os.path.join(d, "x500-quiet.json")
        with open(quiet, "w") as f:
            json.dump(QUIET, f)
        for s in map(int, a.seeds.split(",")):
            noisy = tune(tool, "x500", f"{d}/n.json", s, a.evals, a.optimizer)["best"]
            tune(tool, quiet, f"{d}/q.json", s, a.evals, a.optimizer)
            flown = tune(tool, "x500", f"{d}/qn.json", s, a.evals, a.optimizer,
                         gains=f"{d}/q.json")["initial"]
            (itae_n, jit_n, kd_n), (itae_q, jit_q, kd_q) = figures(noisy), figures(flown)
            lower = [k for k in kd_n if kd_n[k] < kd_q[k]]
            rows.append((len(lower), len(kd_n), jit_n / jit_q, itae_n / itae_q - 1.0))
            print(f"seed {s}: D gains lower on {len(lower)}/{len(kd_n)} "
                  f"({' '.join(f'{k} {kd_n[k]:.3g}/{kd_q[k]:.3g}' for k in kd_n)}); "
                  f"jitter {jit_n:.4f}/{jit_q:.4f} /s; position ITAE {itae_n:.0f}/{itae_q:.0f} "
                  f"({100 * rows[-1][3]:+.1f} %); noise-tuned feasible {noisy.get('feasible')}",
                  flush=True)

    def spread(i, fmt):
        v = sorted(r[i] for r in rows)
        return f"{fmt(statistics.median(v))} [{fmt(v[0])} - {fmt(v[-1])}]"
    print(f"median over {len(rows)} seeds ({a.optimizer}, {a.evals} evaluations): D gains lower "
          f"{spread(0, lambda x: f'{x:g}')} of {rows[0][1]}; jitter ratio "
          f"{spread(2, lambda x: f'{x:.2f}')}; position ITAE {spread(3, lambda x: f'{100 * x:+.1f} %')}")


if __name__ == "__main__":
    main()
