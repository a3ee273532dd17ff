"""Parameter sweeps: every backend reproduces the closed forms point by point, resume loses nothing.

The study functions below are top level so that loky and dask can pickle them by reference.  The
numba-backed one uses the neo-Hookean uniform kernels, whose closed forms (``eq_P``, ``eq_T`` and
the spinodal function) are written out by hand here.
"""

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np
import pytest

import capelastic as ce
from capelastic.studies.sweeps import SweepResult, make_grid, study_coexistence, study_critical_point, sweep

HERE = Path(__file__).resolve().parent


# --------------------------------------------------------------------------- studies (top level: picklable)
def study_uniform(alpha, h):
    """Uniform neo-Hookean cylinder through the compiled kernels."""
    m = ce.SlenderModel(ce.NeoHookean(), alpha)
    return {"P": m.uniform_pressure(h), "Tu": m.uniform_tension(h), "alpha_s": m.spinodal(h),
            "vec": np.array([h, alpha])}


def closed_uniform(alpha, h):
    # eq_P, eq_T (paper) and alpha_s = (h w'' - w')/2 with w = h^2 (h^-4 + 2 h^2 - 3)/2
    return {"P": 1 / h + (2 * h**2 - 1 / (2 * h**4)) / alpha, "Tu": h + (h**-2 - h**4) / alpha,
            "alpha_s": 2 / h**3 + 4 * h**3}


CALLS: list = []


def study_sleepy(alpha, h, delay=0.0):
    """Pure-python closed forms; announces each call on stderr (the kill test watches it)."""
    CALLS.append((alpha, h))
    sys.stderr.write(f"start {alpha} {h}\n")
    sys.stderr.flush()
    time.sleep(delay)
    return closed_uniform(alpha, h)


GRID = {"alpha": [8.0, 20.0], "h": [0.5, 1.0, 1.5]}


def _check_against_closed_forms(res: SweepResult, grid=GRID):
    assert res.names == tuple(grid)
    assert len(res) == math.prod(len(v) for v in grid.values())
    assert res.complete and not res.failed.any()
    # grid order: Cartesian product, last name fastest
    assert [(p["alpha"], p["h"]) for p in res.points] == [(a, h) for a in grid["alpha"] for h in grid["h"]]
    for p, r in zip(res.points, res.results):
        exp = closed_uniform(p["alpha"], p["h"])
        for k, v in exp.items():
            assert float(r[k]) == pytest.approx(v, rel=1e-13)


@pytest.fixture(scope="module", autouse=True)
def _warm_kernels():
    # Compile the uniform module once in this process: workers then load it from the disk cache.
    study_uniform(10.0, 1.0)


# --------------------------------------------------------------------------- backends
def test_sequential_and_columns(tmp_path):
    res = sweep(study_uniform, GRID, progress=False)
    _check_against_closed_forms(res)
    np.testing.assert_array_equal(res.parameter("h"), np.tile(GRID["h"], 2))
    assert res.column("vec").shape == (6, 2)
    np.testing.assert_array_equal(res.column("vec")[:, 0], res.parameter("h"))
    t = res.table()
    assert set(t) == {"alpha", "h", "P", "Tu", "alpha_s"}  # 'vec' is not a scalar column


def test_loky_two_jobs():
    res = sweep(study_uniform, GRID, n_jobs=2, backend="loky", progress=False)
    _check_against_closed_forms(res)
    assert np.all(res.seconds >= 0)


def test_threading_explicit_points():
    pts = [{"alpha": 8.0, "h": 0.5}, {"alpha": 20.0, "h": 1.5}]
    res = sweep(study_uniform, pts, n_jobs=2, backend="threading", progress=False)
    assert res.points == pts
    for p, r in zip(pts, res.results):
        assert float(r["P"]) == pytest.approx(closed_uniform(**p)["P"], rel=1e-13)


def test_dask_local_cluster(tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(n_workers=2, processes=True, threads_per_worker=1, dashboard_address=":0",
                                  silence_logs=40) as cluster, distributed.Client(cluster) as client:
        res = sweep(study_uniform, GRID, backend="dask", client=client, progress=False, output=tmp_path / "d.h5")
        _check_against_closed_forms(res)
        # ran on the cluster's worker processes, not here
        assert len(client.scheduler_info()["workers"]) == 2
        # the current client is picked up without client=
        res2 = sweep(study_sleepy, {"alpha": [8.0], "h": [0.5, 2.0]}, backend="dask", progress=False)
        assert float(res2.results[1]["Tu"]) == pytest.approx(closed_uniform(8.0, 2.0)["Tu"], rel=1e-15)
    _check_against_closed_forms(SweepResult.from_hdf5(tmp_path / "d.h5"))


def test_dask_without_client_is_a_clear_error():
    pytest.importorskip("dask.distributed")
    with pytest.raises(ValueError, match=r"Client\(address\)"):
        sweep(study_sleepy, GRID, backend="dask")


# --------------------------------------------------------------------------- files and resume
def test_hdf5_round_trip_with_recorded_errors(tmp_path):
    # alpha = 5 < alpha_c = sqrt(32): no coexistence, recorded instead of aborting
    grid = {"alpha": [5.0, 12.0], "material": ["gent"], "Jm": [20]}
    res = sweep(study_coexistence, grid, errors="record", progress=False, output=tmp_path / "c.h5")
    assert res.complete and res.failed.tolist() == [True, False]
    assert res.errors[0].startswith("NoSolutionError") and "alpha_c" in res.errors[0]
    r = res.results[1]
    direct = ce.SlenderModel(ce.Gent(20.0), 12.0)
    # the coexisting pair shares pressure and tension (eq_P, eq_T)
    assert direct.uniform_pressure(float(r["h1"])) == pytest.approx(float(r["pbar"]), rel=1e-12)
    assert direct.uniform_pressure(float(r["h2"])) == pytest.approx(float(r["pbar"]), rel=1e-12)
    assert direct.uniform_tension(float(r["h2"])) == pytest.approx(float(r["Tbar"]), rel=1e-12)
    back = SweepResult.from_hdf5(tmp_path / "c.h5")
    assert back.points == res.points and back.errors == res.errors and back.names == res.names
    assert isinstance(back.points[0]["Jm"], int) and back.points[0]["material"] == "gent"
    np.testing.assert_array_equal(back.column("h1"), res.column("h1"))
    assert np.isnan(back.column("h1")[0])
    res.to_hdf5(tmp_path / "c2.h5")
    again = SweepResult.from_hdf5(tmp_path / "c2.h5")
    np.testing.assert_array_equal(again.column("Tbar"), res.column("Tbar"))
    with h5py.File(tmp_path / "c.h5") as f:  # numbers and strings only, with provenance
        assert f.attrs["kind"] == "sweep" and "capelastic_version" in f.attrs
        assert f["points/0000001/h1"].dtype == np.float64


def test_resume_after_kill(tmp_path):
    """A sweep killed with SIGKILL resumes: done points are kept, only the missing ones run."""
    out = tmp_path / "kill.h5"
    grid = {"alpha": [8.0, 20.0], "h": [0.5, 1.0, 1.5, 2.0], "delay": [0.3]}
    code = (f"import sys; sys.path.insert(0, {str(HERE)!r}); import test_sweeps as t; "
            f"t.sweep(t.study_sleepy, {grid!r}, n_jobs=1, progress=False, output={str(out)!r})")
    proc = subprocess.Popen([sys.executable, "-c", code], stderr=subprocess.PIPE, text=True)
    started = 0
    try:
        for line in proc.stderr:
            started += line.startswith("start")
            if started == 4:  # points 0, 1, 2 are written and flushed before point 3 starts
                break
        proc.send_signal(signal.SIGKILL)
    finally:
        proc.wait(timeout=30)
        proc.stderr.close()
    assert started == 4, "the sweep process died before it was killed"
    partial = SweepResult.from_hdf5(out)
    done_before = set(np.flatnonzero(partial.done))
    assert {0, 1, 2} <= done_before and len(done_before) < 8
    # A point group left without its completion flag (killed mid-write) must be rerun.
    with h5py.File(out, "a") as f:
        del f["points/0000000"].attrs["complete"]
    CALLS.clear()
    res = sweep(study_sleepy, grid, progress=False, output=out)
    ran = {i for i, p in enumerate(res.points) if (p["alpha"], p["h"]) in CALLS}
    assert ran == (set(range(8)) - done_before) | {0}
    assert len(CALLS) == len(ran)
    np.testing.assert_array_equal(res.seconds[1:3], partial.seconds[1:3])  # kept, not recomputed
    for p, r in zip(res.points, res.results):
        assert float(r["P"]) == pytest.approx(closed_uniform(p["alpha"], p["h"])["P"], rel=1e-15)
    # A third call finds everything done and runs nothing.
    CALLS.clear()
    sweep(study_sleepy, grid, progress=False, output=out)
    assert CALLS == []


def test_resume_refuses_a_different_sweep(tmp_path):
    out = tmp_path / "a.h5"
    sweep(study_sleepy, {"alpha": [8.0], "h": [1.0]}, output=out, progress=False)
    with pytest.raises(ce.CheckpointError, match="different sweep"):
        sweep(study_sleepy, {"alpha": [9.0], "h": [1.0]}, output=out, progress=False)
    with pytest.raises(ce.CheckpointError, match="different sweep"):
        sweep(study_uniform, {"alpha": [8.0], "h": [1.0]}, output=out, progress=False)
    foreign = tmp_path / "foreign.h5"
    with h5py.File(foreign, "w") as f:
        f.attrs["format"] = "something-else"
    with pytest.raises(ce.CheckpointError):
        sweep(study_sleepy, {"alpha": [8.0], "h": [1.0]}, output=foreign, progress=False)
    with pytest.raises(ce.CheckpointError):
        SweepResult.from_hdf5(foreign)


# --------------------------------------------------------------------------- bad input
@pytest.mark.parametrize("grid, match", [
    ({}, "empty"),
    ([], "empty"),
    ({"alpha": []}, "alpha.*empty"),
    ({"alpha": [1.0], "h": [1.0], "gamma": [1.0]}, r"unknown parameter.*gamma"),
    ({"alpha": [1.0]}, r"needs parameter.*'h'"),
    ({"alpha": [1.0], "h": [None]}, r"h.*not a number"),
    ([{"alpha": 1.0, "h": 1.0}, {"alpha": 1.0}], "point 1"),
])
def test_bad_grid(grid, match):
    with pytest.raises(ValueError, match=match):
        sweep(study_sleepy, grid)


def test_bad_backend_and_options():
    with pytest.raises(ValueError, match=r"backend='spark'.*loky"):
        sweep(study_sleepy, GRID, backend="spark")
    with pytest.raises(ValueError, match=r"errors='ignore'"):
        sweep(study_sleepy, GRID, errors="ignore")
    with pytest.raises(ValueError, match="n_jobs=0"):
        sweep(study_sleepy, GRID, n_jobs=0)
    with pytest.raises(ValueError, match="top-level"):
        sweep(lambda alpha, h: {}, GRID, backend="loky")


def test_study_must_return_numbers():
    with pytest.raises(ValueError, match="numbers"):
        sweep(study_returns_text, {"x": [1.0]})
    with pytest.raises(ValueError, match="dict"):
        sweep(study_returns_list, {"x": [1.0]})


def study_returns_text(x):
    return {"x": "one"}


def study_returns_list(x):
    return [x]


def test_make_grid_product_order():
    names, pts = make_grid({"a": [1, 2], "b": "s", "c": np.array([0.5, 1.5])})
    assert names == ("a", "b", "c")
    assert pts == [{"a": 1, "b": "s", "c": 0.5}, {"a": 1, "b": "s", "c": 1.5},
                   {"a": 2, "b": "s", "c": 0.5}, {"a": 2, "b": "s", "c": 1.5}]


# --------------------------------------------------------------------------- built-in studies and CLI
def test_study_coexistence_neo_hookean_large_alpha():
    # la_asmp: h1 -> (2 alpha)^(-1/3), h2 -> alpha^(1/3) for alpha -> inf; errors fall with alpha
    errs = []
    for a in (1e3, 1e4):
        r = study_coexistence(a)
        errs.append(abs(r["h1"] * (2 * a) ** (1 / 3) - 1))
        assert r["h2"] / a ** (1 / 3) == pytest.approx(1, rel=0.05)
    assert errs[1] < errs[0] < 0.1
    with pytest.raises(ValueError, match="Jm"):
        study_coexistence(10.0, material="neo-hookean", Jm=10.0)


def test_study_critical_point():
    r = study_critical_point()
    assert r["alpha_c"] == pytest.approx(math.sqrt(32), rel=1e-12)
    assert r["h_c"] == pytest.approx(2 ** (-1 / 6), rel=1e-7)


def _cli(*args, env=None):
    return subprocess.run([sys.executable, "-m", "capelastic", *args], capture_output=True, text=True,
                          env=env or os.environ.copy(), timeout=120)


def test_cli_sweep_json_and_resume(tmp_path):
    out = tmp_path / "s.h5"
    args = ["sweep", "coexistence", "--alpha", "5", "10", "--material", "gent", "--Jm", "10", "20",
            "-o", str(out), "--json"]
    p = _cli(*args)
    assert p.returncode == 0, p.stderr
    obj = json.loads(p.stdout)
    assert obj["n_points"] == 4 and obj["n_done"] == 4 and obj["n_failed"] == 2
    assert obj["columns"]["Jm"] == [10.0, 20.0, 10.0, 20.0]
    assert obj["columns"]["h1"][:2] == [None, None]
    r = study_coexistence(10.0, material="gent", Jm=20.0)
    assert obj["columns"]["h2"][3] == pytest.approx(r["h2"], rel=1e-14)
    # rerun: everything is in the file already; same numbers
    p2 = _cli(*args)
    assert json.loads(p2.stdout)["columns"] == obj["columns"]
    bad = _cli("sweep", "critical-point", "--alpha", "10")
    assert bad.returncode == 2 and "--alpha does not apply" in bad.stderr


def test_progress_bar_only_when_asked_or_on_a_terminal(capsys):
    grid = {"alpha": [8.0], "h": [1.0, 2.0]}
    sweep(study_sleepy, grid, progress=True)
    assert "sweep" in capsys.readouterr().err  # tqdm's bar, on stderr
    sweep(study_sleepy, grid)  # stderr is captured, not a terminal: no bar
    assert "sweep" not in capsys.readouterr().err


def study_fails_at_large_h(alpha, h):
    if h > 1.2:
        raise ce.NoSolutionError(f"h={h} too large")
    return closed_uniform(alpha, h)


def test_abort_keeps_the_points_done(tmp_path):
    out = tmp_path / "abort.h5"
    with pytest.raises(ce.NoSolutionError, match="h=1.5"):
        sweep(study_fails_at_large_h, GRID, output=out, progress=False)
    partial = SweepResult.from_hdf5(out)
    assert partial.done.tolist() == [True, True, False, False, False, False]  # sequential, grid order
    assert float(partial.results[1]["Tu"]) == pytest.approx(closed_uniform(8.0, 1.0)["Tu"], rel=1e-15)
    # recording instead: the failing points carry their message, the rest are computed
    res = sweep(study_fails_at_large_h, GRID, output=out, progress=False, errors="record")
    assert res.failed.tolist() == [False, False, True, False, False, True]
    assert res.errors[2] == "NoSolutionError: h=1.5 too large"


def test_study_fastest_mode_reproduces_eq_star():
    from capelastic.studies.sweeps import study_fastest_mode

    res = sweep(study_fastest_mode, {"alpha": [5.0, 10.0, 100.0], "Oh": [0.1, 1.0]}, errors="record", progress=False)
    assert res.failed.tolist() == [True, True, False, False, False, False]  # alpha < 6: stable thread
    assert "alpha_s" in res.errors[0]
    for p, r in zip(res.points[2:], res.results[2:]):
        a, Oh = p["alpha"], p["Oh"]
        qs = math.sqrt(1 - 6 / a) / math.sqrt(2 + 3 * math.sqrt(2) * Oh)  # eq:star
        q2 = qs**2
        om = (-3 * Oh * q2 + math.sqrt(9 * Oh**2 * q2**2 + 2 * (q2 * (1 - 6 / a) - q2**2))) / 2  # eq:dispersion
        assert float(r["q"]) == pytest.approx(qs, rel=1e-13)
        assert float(r["omega"]) == pytest.approx(om, rel=1e-12)
        assert float(r["q_m"]) == pytest.approx(math.sqrt(1 - 6 / a), rel=1e-13)
