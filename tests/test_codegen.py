"""The kernel cache: compiled once, loaded by every later process, never recompiled for new
parameter values; generated modules are plain Python importing only math/numpy/numba; statics
derive and compile nothing of the dynamics."""

import ast
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import capelastic as ce
from capelastic import codegen

PROBE = r"""
import json, sys
import capelastic as ce
from capelastic import codegen
m = ce.SlenderModel(ce.NeoHookean(), 7.5)
a = m.spinodal(1.0)
print(json.dumps({"spinodal": a, "events": codegen.EVENTS, "derived": sorted(m.derived),
                  "solvers": sorted(k for k in sys.modules if k.startswith("capelastic.solvers"))}))
"""


def _run(args, cache):
    env = {**os.environ, "CAPELASTIC_CACHE_DIR": str(cache)}
    p = subprocess.run([sys.executable, *args], capture_output=True, text=True, env=env, timeout=180)
    assert p.returncode == 0, p.stderr
    return p


@pytest.fixture(scope="module")
def fresh_cache(tmp_path_factory):
    """A private cache dir (never the session's or the user's) and two processes run on it."""
    cache = tmp_path_factory.mktemp("kernel-cache")
    first = json.loads(_run(["-c", PROBE], cache).stdout)
    second = json.loads(_run(["-c", PROBE], cache).stdout)
    return cache, first, second


def test_second_process_loads_from_cache(fresh_cache):
    _, first, second = fresh_cache
    assert [e["kind"] for e in first["events"]] == ["slender-uniform"]
    assert first["events"][0]["action"] == "compiled"
    assert second["events"][0]["action"] == "loaded from cache"
    assert second["events"][0]["module"] == first["events"][0]["module"]
    assert second["events"][0]["cache_misses"] == 0 and second["events"][0]["cache_hits"] > 0
    assert first["spinodal"] == second["spinodal"] == pytest.approx(6.0, rel=1e-15)


def test_statics_derive_nothing_of_dynamics(fresh_cache):
    _, first, _ = fresh_cache
    # the spinodal needs the uniform kernels only: no other module kind, no solver imported
    assert {e["kind"] for e in first["events"]} == {"slender-uniform"}
    # the flat public API imports the statics solvers (pure Python, nothing derived); the dynamics
    # and eigen solvers, which register dynamics kernels, stay unimported
    assert not {"capelastic.solvers.slender.timestepping", "capelastic.solvers.axisymmetric.stability"} & set(first["solvers"])
    static = {"w", "E", "lagrangian", "pressure", "tension", "uniform_pressure", "uniform_tension", "spinodal"}
    assert set(first["derived"]) <= static
    assert "spinodal" in first["derived"]


def test_generated_modules_import_only_math_numpy_numba(fresh_cache):
    cache, _, _ = fresh_cache
    files = sorted(Path(cache).glob("_ce_*.py"))
    assert files
    for f in files:
        tree = ast.parse(f.read_text(), filename=str(f))  # valid Python
        roots = set()
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                roots |= {a.name.split(".")[0] for a in node.names}
            elif isinstance(node, ast.ImportFrom):
                roots.add((node.module or "").split(".")[0])
            elif isinstance(node, ast.Call) and getattr(node.func, "id", None) in ("exec", "eval", "__import__"):
                pytest.fail(f"{f.name}: calls {node.func.id}")
        assert roots <= {"math", "numpy", "numba"}, (f.name, roots)


def test_cache_info_and_clear_cli(fresh_cache, monkeypatch):
    cache = Path(fresh_cache[0])  # leaves it populated again at the end (other tests read it)
    info = json.loads(_run(["-m", "capelastic", "cache", "info", "--json"], cache).stdout)
    assert info["cache_dir"] == str(cache)
    assert info["modules"] == 1 and info["kinds"] == {"slender-uniform": 1} and info["bytes"] > 0
    assert list(cache.glob("_ce_*.py")) and list((cache / "__pycache__").glob("_ce_*"))
    cleared = json.loads(_run(["-m", "capelastic", "cache", "clear", "--json"], cache).stdout)
    assert cleared["removed"] >= 2 and cleared["cache_dir"] == str(cache)
    assert not list(cache.glob("_ce_*.py")) and not list((cache / "__pycache__").glob("_ce_*"))
    monkeypatch.setenv("CAPELASTIC_CACHE_DIR", str(cache))
    assert codegen.cache_info()["modules"] == 0
    # after clearing, the next process compiles again
    ev = json.loads(_run(["-c", PROBE], cache).stdout)["events"]
    assert ev[0]["action"] == "compiled"


def _signatures(ks):
    # a kernel is a cfunc: one compiled signature by construction; count what the module holds
    mod = ks.module
    return {name: len(getattr(getattr(mod, name), "signatures", [None])) for name in ks.info}


def test_new_parameter_values_compile_nothing():
    m1 = ce.SlenderModel(ce.Gent(10.0), 10.0)
    a1 = m1.spinodal(np.array([0.9, 1.1]))
    mod = m1.kernels("uniform")
    n_events, sigs = len(codegen.EVENTS), _signatures(mod)
    assert sigs and all(v == 1 for v in sigs.values())
    for Jm, alpha in [(20.0, 10.0), (10.0, 55.0), (3.5, 7.0)]:
        m = ce.SlenderModel(ce.Gent(Jm), alpha, prestretch=1.1)
        m.spinodal(1.0), m.uniform_pressure(0.9), m.uniform_tension(1.2)
        assert m.kernels("uniform") is mod
    assert len(codegen.EVENTS) == n_events
    assert _signatures(mod) == sigs
    # the parameters really are run-time arguments: another Jm gives other numbers
    a2 = ce.SlenderModel(ce.Gent(3.5), 10.0).spinodal(np.array([0.9, 1.1]))
    assert np.all(np.abs(a2 - a1) > 1e-3)


def test_unknown_kernel_kind_is_a_clear_error():
    with pytest.raises(ValueError, match="unknown kernel kind 'nonsense'"):
        ce.SlenderModel(ce.NeoHookean(), 10.0).kernels("nonsense")
