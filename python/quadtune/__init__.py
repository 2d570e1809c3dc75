"""quadtune from Python: simulate, tune and linearize quadrotor control laws, and compute the
stability margins of any SISO loop.

The configs are the command-line tools' (a dict with the keys of a --config JSON file, or None
for the embedded default), the results their reports (dicts), with matrices and trajectories as
numpy arrays. Bad input raises ValueError naming the JSON path (the file is called "config").

    import quadtune
    report, traj = quadtune.simulate({"controller": {"type": "backstepping"},
                                      "scenario": "helix"})
    report["metrics"]["position"]["itae"], traj["x"]
    tuned = quadtune.tune({"scenario": "helix", "tuning": {"max_evals": 100}})
    m = quadtune.margins(A, B, C, D)          # like python-control's stability_margins
"""

import json as _json

import numpy as _np

from . import _quadtune

__all__ = ["simulate", "tune", "linearize", "margins", "list_gains", "scenarios",
           "TuneInterrupted"]


class TuneInterrupted(KeyboardInterrupt):
    """Ctrl-C (or a progress callback raising KeyboardInterrupt) stopped quadtune.tune; the
    report of the best gains found so far is in `.report` (termination reason "interrupted"),
    as quadtune-tune writes it on SIGINT."""

    def __init__(self, report):
        super().__init__("tuning interrupted; the best result so far is in .report")
        self.report = report


def _text(config):
    if config is None:
        return ""
    if not isinstance(config, dict):
        raise ValueError("config: expected a dict (the keys of a --config JSON file) or None")
    return _json.dumps(config, allow_nan=False)


def simulate(config=None, log_every=10):
    """Flies the config's mission like `quadtune-sim --config`. Returns (report, trajectory):
    the sim report as a dict, and the trajectory as a dict of numpy arrays by column name
    ("t", the 16 states, references, set-points, U1..U4, V1..V4, estimates), one sample every
    `log_every` integration steps (0: no trajectory)."""
    report, columns, data = _quadtune.simulate(_text(config), int(log_every))
    return _json.loads(report), {name: data[:, k] for k, name in enumerate(columns)}


def tune(config=None, progress=None, threads=None):
    """Tunes the config's controller like `quadtune-tune --config` (the `tuning` object sets the
    optimizer, budget, free gains, constraints, limits, robustness and validation) and returns
    the tune report as a dict. `progress(evaluations, max_evaluations, best_cost, elapsed_s)` is
    called after each evaluation. Ctrl-C stops the search and raises TuneInterrupted carrying
    the report of the best gains so far."""
    threads = _quadtune.max_threads() if threads is None else int(threads)
    report, interrupted = _quadtune.tune(_text(config), progress, threads)
    report = _json.loads(report)
    if interrupted:
        raise TuneInterrupted(report)
    return report


_MATRIX_KEYS = {"A", "B", "C", "D"}


def _arrays(node):
    if isinstance(node, dict):
        return {k: (_np.array(v, dtype=float) if k in _MATRIX_KEYS and isinstance(v, list)
                    else _arrays(v)) for k, v in node.items()}
    if isinstance(node, list):
        return [_arrays(v) for v in node]
    return node


def linearize(config=None, sampled=False):
    """Linearizes the config's closed loop at hover like `quadtune-linearize --config`
    (`sampled=True`: the sampled-data model, like --sampled). Returns the linearize report as a
    dict whose matrices (open_loop A and B, closed_loop A, every loop_transfer's A, B, C, D) are
    numpy arrays; each loop has its margins."""
    return _arrays(_json.loads(_quadtune.linearize(_text(config), bool(sampled))))


def margins(A, B, C, D, dt=None):
    """Stability margins of the SISO loop L = C (sI - A)^-1 B + D (or, with a sample time dt,
    of the discrete L(z)), for negative feedback 1/(1 + L): gain margin [dB] at the phase
    crossover nearest 0 dB (signed), phase margin [deg] at the worst gain crossover, delay
    margin [s], the symmetric disk margin alpha with the gain range and phase it guarantees,
    closed-loop stability, and every crossing as (frequency_rad_s, value). Infinite margins
    are inf, frequencies that do not exist nan — as in the linearize report."""
    for name, m in (("A", A), ("B", B), ("C", C), ("D", D)):
        if _np.iscomplexobj(m):
            raise ValueError(f"margins: {name}: expected a real matrix, got complex entries")
    return _quadtune.margins(A, B, C, D, 0.0 if dt is None else float(dt))


def list_gains(controller="pid", scenario="aerodrome"):
    """The named gains of the law `controller` flies on `scenario`: {"controller", "law",
    "gains": {name: {"default", "lower", "upper", "unit"}}}."""
    return _json.loads(_quadtune.list_gains(controller, scenario))


def scenarios():
    """The built-in scenario names."""
    return list(_quadtune.scenarios())
