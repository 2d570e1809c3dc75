#!/usr/bin/python3
"""The README's benchmark tables: builds' `quadtune-benchmarks` alternating in one run.

This machine's speed drifts by more than two builds differ (Benchmarks, README), so a figure is
only compared with figures of the same run. Each round runs every binary once in turn (3
repetitions with Google Benchmark's random interleaving); a benchmark's figure is its minimum
real time over all rounds and repetitions. Printed next to each: its throughput as a fraction of
the same binary's `Handwritten` (missions and cost flights), or missions per second over the
same binary's cost flight of that law and scenario (ensembles: the lanes as the counter
`lanes`), or time over that cost flight (gradients); a ratio is printed when its denominator is
among the benchmarks the filter selects. Printed, never asserted.

    benchmarks/alternate.py [--rounds 4] [--filter REGEX] [--json out.json] BINARY [BINARY ...]

    benchmarks/alternate.py --filter 'Handwritten|mission/Pid|cost/Pid' \\
        build/release/benchmarks/quadtune-benchmarks build/native/benchmarks/quadtune-benchmarks
"""
import argparse
import json
import re
import subprocess
import sys

UNIT_MS = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}


def run_once(binary, regex):
    """One run of `binary`: {name: (real time in ms, counters)}."""
    out = subprocess.run(
        [binary, f"--benchmark_filter={regex}", "--benchmark_repetitions=3",
         "--benchmark_enable_random_interleaving=true", "--benchmark_format=json"],
        capture_output=True, text=True, check=True).stdout
    found = {}
    if not out.strip():  # nothing matched the filter
        return found
    for b in json.loads(out)["benchmarks"]:
        if b.get("run_type") != "iteration" or b.get("error_occurred") or b.get("skipped"):
            continue  # an aggregate, or a kernel this build or processor does not have
        name = b.get("run_name", b["name"])
        ms = b["real_time"] * UNIT_MS[b["time_unit"]]
        if name not in found or ms < found[name][0]:
            found[name] = (ms, b)
    return found


def ratio(name, ms, table):
    """The README's "ratio" of one benchmark of one binary, or None."""
    hw = table.get("Handwritten")
    single_state = re.search(r"Mrac|RotorAsmc", name)  # 20 s of one state: not comparable
    if re.match(r"(mission|cost)/", name) and hw and not single_state:
        return f"{hw[0] / ms:.3f}"
    m = re.match(r"(ensemble|ensemble_kernel|gradient|kernel_gradient)/([A-Za-z]+_[a-z_]+?)"
                 r"(_portable|_x86_64_v[34]|_3free_.*)?$", name)
    if not m:
        return None
    cost = table.get(f"cost/{m.group(2)}")
    if not cost:
        return None
    if m.group(1).startswith("ensemble"):
        lanes = table[name][1].get("lanes")
        return f"{lanes * cost[0] / ms:.2f}x" if lanes else None
    return f"{ms / cost[0]:.2f}x"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("binaries", nargs="+")
    ap.add_argument("--rounds", type=int, default=4, choices=range(1, 101), metavar="1..100")
    ap.add_argument("--filter", default=".")
    ap.add_argument("--json", help="write the minima here")
    a = ap.parse_args()
    best = [dict() for _ in a.binaries]
    for _ in range(a.rounds):
        for i, b in enumerate(a.binaries):
            for name, (ms, record) in run_once(b, a.filter).items():
                if name not in best[i] or ms < best[i][name][0]:
                    best[i][name] = (ms, record)
    names = sorted({n for t in best for n in t})
    if not names:
        sys.exit(f"alternate.py: no benchmark matches --filter {a.filter!r}")
    for i, b in enumerate(a.binaries):
        print(f"[{i}] {b}")
    width = max(len(n) for n in names)
    print(" " * width, *[f"{f'[{i}] ms':>10} {'ratio':>7}" for i in range(len(a.binaries))])
    for n in names:
        cells = []
        for t in best:
            if n in t:
                r = ratio(n, t[n][0], t) or ""
                cells.append(f"{t[n][0]:10.3f} {r:>7}")
            else:
                cells.append(" " * 18)
        print(n.ljust(width), *cells)
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"binaries": a.binaries,
                       "ms": {n: [t[n][0] if n in t else None for t in best] for n in names}},
                      f, indent=1)


if __name__ == "__main__":
    main()
