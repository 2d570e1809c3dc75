# Python results against the command-line tools on the same config (the same code runs, so the
# reports must be equal, timing fields aside), margins() on textbook loops against independent
# values, bad input, and interrupting a tune.
import json
import math
import os
import signal
import threading

import numpy as np
import pytest

import quadtune

TIMING_KEYS = {"elapsed_s", "threads"}


def without_timing(node):
    if isinstance(node, dict):
        return {k: without_timing(v) for k, v in node.items() if k not in TIMING_KEYS}
    if isinstance(node, list):
        return [without_timing(v) for v in node]
    return node


def listed(node):
    """A linearize report from Python with its numpy arrays back as lists."""
    if isinstance(node, dict):
        return {k: listed(v) for k, v in node.items()}
    if isinstance(node, list):
        return [listed(v) for v in node]
    if isinstance(node, np.ndarray):
        return node.tolist()
    return node


def write(tmp_path, name, doc):
    p = tmp_path / name
    p.write_text(json.dumps(doc))
    return p


def test_simulate_equals_quadtune_sim(cli, tmp_path):
    config = {"controller": {"type": "backstepping"}, "scenario": "helix-climb"}
    report, traj = quadtune.simulate(config, log_every=10)
    r = cli("quadtune-sim", "--config", write(tmp_path, "c.json", config), "--out", "s.json",
            "--trajectory", "s.csv", "--log-every", "10")
    assert r.returncode == 0, r.stderr
    assert report == json.loads((tmp_path / "s.json").read_text())  # bit-identical numbers
    csv = np.genfromtxt(tmp_path / "s.csv", delimiter=",", names=True)
    assert len(traj["t"]) == len(csv["t"]) == 5001
    for name in ("t", "x", "z", "phi", "U1", "V3"):
        np.testing.assert_allclose(traj[name], csv[name], rtol=1e-9)  # CSV keeps 10 digits
    # The embedded default is Table 3.3 on aerodrome (SPEC §4.1): ITAE 6150 m s².
    default, _ = quadtune.simulate()
    assert default["law"] == "cascade-pid"
    assert default["metrics"]["position"]["itae"] == pytest.approx(6150.5, abs=0.1)


def test_tune_equals_quadtune_tune_at_the_same_seed(cli, tmp_path):
    config = {"scenario": "helix",
              "tuning": {"max_evals": 30, "seed": 3, "limits": "none",
                         "free": ["x.kp", "x.kd", "U1.kp"], "validate": ["helix-climb"]}}
    seen = []
    report = quadtune.tune(config, progress=lambda *p: seen.append(p), threads=2)
    r = cli("quadtune-tune", "--config", write(tmp_path, "c.json", config), "--out", "t.json",
            "--threads", "2")
    assert r.returncode == 0, r.stderr
    assert without_timing(report) == without_timing(json.loads((tmp_path / "t.json").read_text()))
    assert report["best"]["cost"] <= report["initial"]["cost"]
    assert len(seen) == report["evaluations"]
    assert seen[-1][2] == pytest.approx(report["best"]["cost"])


def test_linearize_equals_quadtune_linearize(cli, tmp_path):
    for controller, sampled in (("pid", False), ("backstepping", False), ("adaptive", True)):
        config = {"controller": {"type": controller}}
        report = quadtune.linearize(config, sampled=sampled)
        args = ["--config", write(tmp_path, "c.json", config), "--out", "l.json"]
        r = cli("quadtune-linearize", *args, *(["--sampled"] if sampled else []))
        assert r.returncode == 0, r.stderr
        assert listed(report) == json.loads((tmp_path / "l.json").read_text())
        L = report["loops"][1]["loop_transfer"]
        assert isinstance(L["A"], np.ndarray) and L["B"].shape == (L["A"].shape[0], 1)
        # margins() of the reported loop transfer gives the reported margin.
        m = quadtune.margins(L["A"], L["B"], L["C"], L["D"], dt=L["sample_time_s"] or None)
        assert m["phase_margin_deg"] == pytest.approx(report["loops"][1]["phase_margin_deg"],
                                                      rel=1e-9)


def companion(den):
    """Controllable canonical (A, B, C, D) of 1/den(s), den monic."""
    n = len(den) - 1
    A = np.zeros((n, n))
    A[:-1, 1:] = np.eye(n - 1)
    A[-1, :] = -np.array(den[:0:-1], dtype=float)
    B = np.zeros((n, 1))
    B[-1, 0] = 1.0
    C = np.zeros((1, n))
    C[0, 0] = 1.0
    return A, B, C, np.zeros((1, 1))


def test_margins_of_textbook_loops():
    # L(s) = 1/(s³ + 2s² + s) = 1/(s (s+1)²): phase −180° at ω = 1, |L(j1)| = 1/2, so GM =
    # 20 log10 2 = 6.02 dB; |L| = 1 at ω = 0.6823 (ω (1 + ω²) = 1), PM = 180 − 90 − 2 atan ω
    # = 21.4°; delay margin PM / ω.
    A, B, C, D = companion([1, 2, 1, 0])
    m = quadtune.margins(A, B, C, D)
    wc = 0.6823278038280193  # the real root of ω³ + ω − 1
    pm = 90.0 - 2.0 * math.degrees(math.atan(wc))
    assert m["gain_margin_db"] == pytest.approx(20 * math.log10(2.0), abs=1e-6)
    assert m["phase_crossover_rad_s"] == pytest.approx(1.0, rel=1e-6)
    assert m["phase_margin_deg"] == pytest.approx(pm, abs=1e-6)
    assert m["phase_margin_deg"] == pytest.approx(21.39, abs=0.01)
    assert m["gain_crossover_rad_s"] == pytest.approx(wc, rel=1e-6)
    assert m["delay_margin_s"] == pytest.approx(math.radians(pm) / wc, rel=1e-6)
    assert m["closed_loop_stable"]
    # Its zero-order-hold equivalent at T = 0.1 s (scipy.signal.cont2discrete), against a dense
    # sweep of L(e^{jωT}) done here in numpy: the hold's lag lowers the margins.
    from scipy.signal import cont2discrete
    T = 0.1
    Ad, Bd, Cd, Dd, _ = cont2discrete((A, B, C, D), T, method="zoh")
    md = quadtune.margins(Ad, Bd, Cd, Dd, dt=T)
    w = np.linspace(0.3, 1.5, 240001)
    z = np.exp(1j * w * T)
    Lz = np.array([(Cd @ np.linalg.solve(zk * np.eye(3) - Ad, Bd))[0, 0] + Dd[0, 0] for zk in z])
    k = np.argmin(np.abs(np.abs(Lz) - 1.0))
    assert md["gain_crossover_rad_s"] == pytest.approx(w[k], abs=1e-4)
    assert md["phase_margin_deg"] == pytest.approx(180.0 + math.degrees(np.angle(Lz[k])),
                                                   abs=1e-3)
    assert md["phase_margin_deg"] < pm
    assert md["gain_margin_db"] < m["gain_margin_db"]
    # The same discrete matrices read at T = 1e10 s are the loop with time stretched 1e11-fold:
    # the same margins at frequencies 1e11 times lower (the grid once ran backwards there).
    slow = quadtune.margins(Ad, Bd, Cd, Dd, dt=1e10)
    assert slow["phase_margin_deg"] == pytest.approx(md["phase_margin_deg"], abs=1e-6)
    assert slow["gain_margin_db"] == pytest.approx(md["gain_margin_db"], abs=1e-6)
    assert slow["gain_crossover_rad_s"] == pytest.approx(md["gain_crossover_rad_s"] * 1e-11,
                                                         rel=1e-6)
    # A loop that never crosses: L = 0.5 / (s + 1) has infinite margins.
    inf = quadtune.margins([[-1.0]], [[1.0]], [[0.5]], [[0.0]])
    assert math.isinf(inf["gain_margin_db"]) and math.isinf(inf["phase_margin_deg"])
    assert math.isnan(inf["gain_crossover_rad_s"])


def test_bad_input_raises_value_error_naming_the_path():
    with pytest.raises(ValueError, match=r"config: /vehicle/mass"):
        quadtune.simulate({"vehicle": {"mass": -1.0}})
    with pytest.raises(ValueError, match=r"config: /vehicle/masss: unknown key"):
        quadtune.simulate({"vehicle": {"masss": 1.0}})
    with pytest.raises(ValueError, match=r"config"):
        quadtune.simulate("not a dict")
    with pytest.raises(ValueError, match=r"unknown controller"):
        quadtune.list_gains("lqr")
    with pytest.raises(ValueError, match=r"SISO"):
        quadtune.margins(np.eye(2), np.ones((2, 2)), np.ones((1, 2)), [[0.0]])
    with pytest.raises(ValueError, match=r"tuning"):
        quadtune.tune({"scenario": "helix", "tuning": {"max_evals": -3}})
    with pytest.raises(ValueError, match=r"log_every"):
        quadtune.simulate(None, log_every=-1)
    with pytest.raises(ValueError, match=r"threads: expected 1 to 1024"):
        quadtune.tune({"scenario": "helix", "tuning": {"max_evals": 2}}, threads=0)
    with pytest.raises(ValueError, match=r"dt: expected a sample time >= 0"):
        quadtune.margins([[-1.0]], [[1.0]], [[1.0]], [[0.0]], dt=-0.1)
    with pytest.raises(ValueError, match=r"not finite"):
        quadtune.margins([[float("nan")]], [[1.0]], [[1.0]], [[0.0]])
    with pytest.raises(ValueError, match=r"A: expected a real matrix"):
        quadtune.margins([[-1.0 + 1j]], [[1.0]], [[1.0]], [[0.0]])
    with pytest.raises(ValueError, match=r"at most 500 states, got 501"):
        quadtune.margins(-np.eye(501), np.ones((501, 1)), np.ones((1, 501)), [[0.0]])
    with pytest.raises(ValueError, match=r"rows, more than the 1e6"):
        quadtune.simulate({"scenario": {"name": "h", "duration_s": 20000, "reference": {"z": 1}}},
                          log_every=1)


def test_interrupting_a_tune_returns_the_best_so_far():
    config = {"scenario": "helix", "tuning": {"max_evals": 100000, "limits": "none"}}

    def stop_at_20(evaluations, max_evaluations, best, elapsed):
        if evaluations == 20:
            raise KeyboardInterrupt

    with pytest.raises(quadtune.TuneInterrupted) as e:
        quadtune.tune(config, progress=stop_at_20)
    report = e.value.report
    assert report["termination"]["reason"] == "interrupted"
    assert 20 <= report["evaluations"] < 100
    assert report["best"]["cost"] <= report["initial"]["cost"]
    # A real SIGINT (Ctrl-C in a terminal) delivered to the process while the kernel runs.
    timer = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(quadtune.TuneInterrupted) as e:
        quadtune.tune(config)
    timer.join()
    assert e.value.report["termination"]["reason"] == "interrupted"
    # A progress callback's own error propagates.
    with pytest.raises(ZeroDivisionError):
        quadtune.tune(config, progress=lambda *a: 1 / 0)


def test_list_gains_and_scenarios():
    assert "aerodrome" in quadtune.scenarios() and len(quadtune.scenarios()) == 8
    g = quadtune.list_gains("pid")["gains"]
    assert g["U3.kd"]["default"] == 4.0  # Table 3.3
    assert len(quadtune.list_gains("adaptive", "mrac-sine")["gains"]) >= 1
