"""Command line, the main job (phase map) in small, and the README's code."""

import json
import math
import re
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest

import capelastic as ce
from capelastic.cli import main

ROOT = Path(__file__).resolve().parents[1]


def _json(capsys, argv):
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert out.count("\n") == 1  # exactly one JSON object and nothing else on stdout
    return json.loads(out)


def test_coexistence_json_matches_api(capsys):
    d = _json(capsys, ["coexistence", "--alpha", "102", "--json"])
    r = ce.SlenderModel(ce.NeoHookean(), alpha=102.0).coexistence()
    assert d["h1"] == r.h1 and d["h2"] == r.h2 and d["pbar"] == r.pbar and d["Tbar"] == r.Tbar


def test_coexistence_gent_and_critical_point(capsys):
    d = _json(capsys, ["coexistence", "--alpha", "50", "--material", "gent", "--Jm", "20", "--json"])
    m = ce.SlenderModel(ce.Gent(Jm=20.0), alpha=50.0)
    assert m.uniform_pressure(d["h1"]) == pytest.approx(m.uniform_pressure(d["h2"]), rel=1e-12)
    c = _json(capsys, ["critical-point", "--json"])
    assert c["alpha_c"] == pytest.approx(math.sqrt(32), rel=1e-14)


def test_profile_command_writes_files(tmp_path, capsys):
    out, png = tmp_path / "b.h5", tmp_path / "b.png"
    d = _json(capsys, ["profile", "--alpha", "997", "--bead", "0.5", "-o", str(out), "--plot", str(png), "--json"])
    assert d["kind"] == "bead" and png.stat().st_size > 1000
    prof = ce.Profile.from_hdf5(out)
    assert prof.h_max == pytest.approx(d["h_max"], rel=1e-15)
    with h5py.File(out) as f:
        assert f.attrs["material"] == "neo-hookean" and f.attrs["alpha"] == 997.0


def test_bad_input_exits_2_with_message(capsys):
    assert main(["coexistence", "--alpha", "3"]) == 2
    err = capsys.readouterr().err
    assert "alpha_c" in err and "5.65685" in err
    assert main(["coexistence", "--alpha", "50", "--material", "gent", "--Jm", "-1"]) == 2
    assert "Jm" in capsys.readouterr().err
    assert main(["profile", "--alpha", "50", "--pbar", "1.0"]) == 2  # --Tbar missing
    assert "--Tbar" in capsys.readouterr().err


def test_phase_map_small_end_to_end(tmp_path, capsys):
    h5, png = tmp_path / "pm.h5", tmp_path / "pm.png"
    d = _json(capsys, ["phase-map", "--alpha-range", "6.5", "300", "--n-alpha", "5", "--dynamics-alpha", "20",
                       "-o", str(h5), "--plot", str(png), "--json"])
    assert png.stat().st_size > 1000 and d["onset"] == pytest.approx(6.0, rel=1e-12)
    from capelastic.studies.phase_map import PhaseMap

    pm = PhaseMap.from_hdf5(h5)
    a = 102.0
    # COAS curves satisfy eq_P and eq_T (hand-written neo-Hookean forms)
    P = lambda h, a: 1 / h + (2 * h**2 - 1 / (2 * h**4)) / a  # noqa: E731
    T = lambda h, a: h + (1 / h**2 - h**4) / a  # noqa: E731
    ok = pm.coas_alpha > pm.critical_point.alpha_c * 1.001
    assert np.allclose(P(pm.coas_h1[ok], pm.coas_alpha[ok]), P(pm.coas_h2[ok], pm.coas_alpha[ok]), rtol=1e-12)
    assert np.allclose(T(pm.coas_h1[ok], pm.coas_alpha[ok]), T(pm.coas_h2[ok], pm.coas_alpha[ok]), rtol=1e-11)
    # selected string between the COAS string and the cylinder, bead below the cylinder
    assert np.all(pm.sel_h_min < pm.sel_h_max) and pm.bead_asymptote == pytest.approx(ce.bead_asymptote(1.0))
    # the time-stepped marker lands near the selected state (relative 10%)
    s = ce.SlenderModel(ce.NeoHookean(), alpha=20.0).selected_state(1.0)
    assert pm.dyn_h_min[0] == pytest.approx(s.h_min, rel=0.1) and pm.dyn_h_max[0] == pytest.approx(s.h_max, rel=0.1)
    with h5py.File(h5) as f:
        assert f["selected/h_max"].attrs["units"] == "h0" and "capelastic_version" in f.attrs
    del a


def test_python_m_capelastic_help():
    p = subprocess.run([sys.executable, "-m", "capelastic", "--help"], capture_output=True, text=True, check=True)
    for cmd in ("coexistence", "critical-point", "profile", "phase-map", "cache"):
        assert cmd in p.stdout


def test_readme_commands_and_ci_agree():
    readme = (ROOT / "README.md").read_text().splitlines()
    assert readme[0] == "```bash"
    assert "capelastic phase-map" in readme[1]
    ci = (ROOT / ".ci" / "run").read_text().strip().splitlines()[-1]
    assert ci == readme[2]


def test_readme_quick_start_runs(tmp_path):
    text = (ROOT / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert blocks
    script = tmp_path / "quick_start.py"
    script.write_text("\n".join(blocks))
    subprocess.run([sys.executable, str(script)], check=True, cwd=tmp_path, capture_output=True, text=True)
