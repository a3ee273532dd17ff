"""The engine shared by the models: parameters by name, kernels shared across parameter values,
everything derived from the energy (a custom surface energy flows through every slender capability),
user laws everywhere (CLI module:Class), the checked kernel contract, content-hash cache keys, the
Result family in a fresh process, and the generic numerics compiled once for every law."""

import json
import math
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import mpmath
import numpy as np
import pytest

import capelastic as ce
from capelastic import codegen
from capelastic.errors import KernelContractError

TESTS = Path(__file__).parent
sys.path.insert(0, str(TESTS))
import user_laws  # noqa: E402


def _env(**extra):
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(TESTS), env.get("PYTHONPATH", "")])
    env.update(extra)
    return env


# --------------------------------------------------------------------------- the model protocol
def test_parameters_by_name_and_shared_kernels():
    m = ce.SlenderModel(ce.Gent(Jm=10.0), alpha=20.0, prestretch=1.1)
    assert m.parameters == {"alpha": 20.0, "prestretch": 1.1, "Jm": 10.0}
    assert m.parameter_names == ("alpha", "Jm")
    k = m.kernels("uniform")
    n_events = len(codegen.EVENTS)
    m2 = m.with_parameters(alpha=55.0, Jm=30.0)
    assert m2.parameters == {"alpha": 55.0, "prestretch": 1.1, "Jm": 30.0}
    assert m2.kernels("uniform") is k and m2.physics is m.physics  # nothing re-derived or recompiled
    assert len(codegen.EVENTS) == n_events
    # the values are run-time arguments: other numbers from the same kernels
    assert m2.uniform_pressure(0.8) != m.uniform_pressure(0.8)
    assert m2.uniform_pressure(0.8) == ce.SlenderModel(ce.Gent(Jm=30.0), 55.0).uniform_pressure(0.8)
    with pytest.raises(ValueError, match="no parameter.*ratio"):
        m.with_parameters(ratio=0.5)
    am = ce.AxisymmetricModel(ce.MooneyRivlin(0.5), 10.0)
    assert am.with_parameters(ratio=1.0).material == ce.MooneyRivlin(1.0)


def test_alpha_independent_results_are_shared():
    from capelastic.solvers.slender import coexistence as C

    m = ce.SlenderModel(user_laws.Yeoh(0.07), 20.0)
    cp = ce.critical_point(m)
    assert ce.critical_point(m.with_parameters(alpha=200.0)) is cp  # memoised per material, not per alpha
    assert C.coexistence(m) is C.coexistence(m)


# --------------------------------------------------------------------------- everything from the energy
@pytest.mark.parametrize("surface", [ce.SurfaceEnergy(gamma=1.1), user_laws.ScaledSurface()],
                         ids=["gamma=1.1", "subclass x1.1"])
def test_custom_surface_energy_through_every_slender_capability(surface):
    r"""1.1 times the standard surface density at alpha is the standard problem at 1.1 alpha with
    pbar and Tbar scaled by 1.1 (divide the energy by 1.1); in time, t -> t / sqrt(1.1) and
    Oh -> Oh / sqrt(1.1) (the capillary time and the Ohnesorge number use the surface tension)."""
    g, a, Oh = 1.1, 30.0, 1.0
    mg = ce.SlenderModel(surface + ce.ElasticEnergy(ce.NeoHookean()), a)
    ms = ce.SlenderModel(ce.NeoHookean(), g * a)
    cg, cs = mg.coexistence(), ms.coexistence()
    assert cg.h1 == pytest.approx(cs.h1, rel=1e-13) and cg.h2 == pytest.approx(cs.h2, rel=1e-13)
    assert cg.pbar == pytest.approx(g * cs.pbar, rel=1e-13) and cg.Tbar == pytest.approx(g * cs.Tbar, rel=1e-13)
    assert ce.critical_point(mg).alpha_c == pytest.approx(ce.critical_point(ms).alpha_c / g, rel=1e-12)
    z = np.linspace(-6.0, 6.0, 25)
    fg, fs = mg.coexistence_profile(), ms.coexistence_profile()
    assert np.max(np.abs(fg.h(z) - fs.h(z))) < 1e-12
    assert np.ptp(fg.T(z)) < 1e-12 and fg.T(z)[0] == pytest.approx(g * fs.Tbar, rel=1e-12)
    p_s = 0.5 * (cs.pbar + float(ms.uniform_pressure(cs.spinodal[0])))
    bg, bs = mg.bead(g * p_s), ms.bead(p_s)
    assert bg.h_max == pytest.approx(bs.h_max, rel=1e-12) and bg.sphericity == pytest.approx(bs.sphericity, rel=1e-12)
    assert np.max(np.abs(bg.pbar_of(z) - g * p_s)) < 1e-10
    q = np.array([0.1, 0.3, 0.5])
    assert np.allclose(mg.growth_rate(q, Oh), math.sqrt(g) * ms.growth_rate(q, Oh / math.sqrt(g)), rtol=1e-13, atol=0)
    fmg, fms = mg.fastest_mode(Oh), ms.fastest_mode(Oh / math.sqrt(g))
    assert fmg.q == pytest.approx(fms.q, rel=1e-13)
    sg, ss = mg.selected_state(Oh), ms.selected_state(Oh / math.sqrt(g))
    assert sg.h_max == pytest.approx(ss.h_max, rel=1e-12) and sg.h_min == pytest.approx(ss.h_min, rel=1e-12)
    assert sg.pbar == pytest.approx(g * ss.pbar, rel=1e-12) and sg.Tbar == pytest.approx(g * ss.Tbar, rel=1e-12)
    assert mg.linear_spectrum(0.3, Oh, n=(32, 64)).omega == pytest.approx(
        math.sqrt(g) * ms.linear_spectrum(0.3, Oh / math.sqrt(g), n=(32, 64)).omega, rel=1e-11)
    kw = dict(length=fms.wavelength, n=48, mode=1, output=None, rtol=1e-9, atol=1e-13, progress=False)
    rg = mg.evolve(Oh=Oh, t_end=150.0 / math.sqrt(g), **kw)
    rs = ms.evolve(Oh=Oh / math.sqrt(g), t_end=150.0, **kw)
    assert np.max(np.abs(rg.h - rs.h)) < 1e-7 and np.max(np.abs(rg.v - math.sqrt(g) * rs.v)) < 1e-7


def test_surface_density_not_of_the_quadrature_form_is_a_clear_error():
    import attrs
    import sympy as sp

    @attrs.frozen
    class Odd(ce.SurfaceEnergy):
        def slender_density(self, h, hp, alpha):
            return 2 * h * (1 + hp**2)  # not a(h) sqrt(1 + h'^2)

    m = ce.SlenderModel(Odd() + ce.ElasticEnergy(ce.NeoHookean()), 20.0)
    assert m.coexistence().h1 > 0  # uniform states need S(h, 0) only
    with pytest.raises(ce.NoSolutionError, match="not of the form a\\(h\\) sqrt"):
        m.coexistence_profile()
    assert sp.simplify(m.physics.surface_expr - 2 * sp.Symbol("h", real=True) * (1 + sp.Symbol("hp", real=True)**2)) == 0


def test_bead_asymptote_is_derived_for_the_law():
    nh = ce.bead_asymptote(1.0)
    assert nh == pytest.approx((2 + 3 * math.sqrt(2)) ** (1 / 6) * (1.5 * math.pi) ** (1 / 3), rel=1e-14)
    assert ce.bead_asymptote(1.0, ce.MooneyRivlin(0.5)) == pytest.approx(nh, rel=1e-14)  # threads thin to 0
    gent = ce.bead_asymptote(1.0, ce.Gent(10.0))  # the string stays at the locking radius
    assert gent < nh - 0.3
    h = [ce.SlenderModel(ce.Gent(10.0), a).selected_state(1.0).h_max for a in (1e3, 1e4, 1e5)]
    d = np.abs(np.array(h) - gent)
    assert d[2] < 1e-4 * gent and d[0] > d[1] > d[2]  # the selected beads approach the derived limit


# --------------------------------------------------------------------------- contract and cache
def test_broken_kernel_contract_is_a_clear_error():
    from capelastic.numerics import quadrature as Q

    m = ce.SlenderModel(ce.NeoHookean(), 20.0)
    with pytest.raises(KernelContractError, match=r"missing kernel 'U0'.*missing kernel 'TP'"):
        Q.LAYOUT.bind(m.kernels("uniform"))  # the uniform kernels are not the quadrature's
    broken = codegen.Layout("a routine", [("P", "vector", 2, 1)])
    with pytest.raises(KernelContractError, match="kernel 'P' is scalar 1 -> 1, a routine needs vector 2 -> 1"):
        broken.bind(m.kernels("uniform"))


def test_cache_key_ignores_docstrings_and_comments_not_code(tmp_path, monkeypatch):
    monkeypatch.syspath_prepend(str(tmp_path))
    variants = {
        "a": '"""Doc."""\ndef f(x):\n    """One."""\n    return x + 1  # comment\n',
        "b": '"""Another doc."""\ndef f(x):\n    """Two."""\n    # a new comment\n    return x + 1\n',
        "c": '"""Doc."""\ndef f(x):\n    """One."""\n    return x + 2\n',
    }
    for k, src in variants.items():
        (tmp_path / f"shaping_{k}.py").write_text(src)
    d = {k: codegen.source_digest(f"shaping_{k}") for k in variants}
    for k in variants:  # the digest is per module name; compare the per-module trees
        codegen.cache._DIGESTS[k] = codegen.cache._DIGESTS.pop(f"shaping_{k}")
    assert codegen.cache._DIGESTS["a"] == codegen.cache._DIGESTS["b"]
    assert codegen.cache._DIGESTS["a"] != codegen.cache._DIGESTS["c"]
    assert d["a"] != d["c"]
    # a change of W changes the module; the same W in another parameter value does not
    names = {ce.SlenderModel(law, 20.0).kernels("uniform").module.__name__
             for law in (ce.NeoHookean(), user_laws.Yeoh(0.05), user_laws.Yeoh(0.2))}
    assert len(names) == 2


def test_edited_kernel_module_is_regenerated(tmp_path, monkeypatch):
    import sympy as sp

    monkeypatch.setenv("CAPELASTIC_CACHE_DIR", str(tmp_path))
    x = sp.Symbol("x", real=True)
    build = lambda: ([codegen.Kernel("f", 2 * x, (x,))], ())  # noqa: E731
    ks = codegen.kernel_module("test-tamper", ["v1"], build)
    path = Path(ks.__file__)
    assert oct(path.stat().st_mode & 0o777) == "0o644"
    assert ks.f(3.0, np.zeros(0)) == 6.0
    path.write_text(path.read_text().replace("2*x", "3*x"))  # tampered
    codegen.cache._LOADED.clear()
    sys.modules.pop(ks.module.__name__, None)
    ks2 = codegen.kernel_module("test-tamper", ["v1"], build)
    assert ks2.f(3.0, np.zeros(0)) == 6.0  # regenerated from the request, not executed as edited
    assert "2*x" in path.read_text()


# --------------------------------------------------------------------------- results in a fresh process
def test_profile_from_hdf5_in_a_fresh_process(tmp_path):
    m = ce.SlenderModel(user_laws.Yeoh(0.05), 60.0)
    prof = m.coexistence_profile()
    path = tmp_path / "front.h5"
    prof.to_hdf5(path)
    code = textwrap.dedent(f"""
        import json, numpy as np
        import user_laws  # the law's module (a file names the class; capelastic never imports it itself)
        import capelastic as ce
        p = ce.read_result({str(path)!r})
        z = np.linspace(-4.0, 4.0, 9)
        print(json.dumps({{"h": p.h(z).tolist(), "T": p.T(z).tolist(), "kind": p.kind,
                           "material": p.material.to_dict()}}))
    """)
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=_env(), timeout=300)
    assert r.returncode == 0, r.stderr[-3000:]
    d = json.loads(r.stdout)
    z = np.linspace(-4.0, 4.0, 9)
    assert d["kind"] == "front" and d["material"]["c2"] == 0.05
    assert np.array_equal(np.array(d["h"]), prof.h(z))
    assert np.ptp(d["T"]) < 1e-12


def test_every_result_has_provenance_and_round_trips(tmp_path):
    m = ce.SlenderModel(ce.Gent(12.0), 40.0)
    for r in (m.coexistence(), ce.critical_point(m), m.fastest_mode(1.0), m.selected_state(1.0)):
        path = tmp_path / f"{r.KIND}.h5"
        r.to_hdf5(path)
        back = ce.read_result(path)
        assert type(back) is type(r) and back.material == r.material
        assert back.provenance["capelastic_version"] == ce.__version__ and "created" in back.provenance
        for k, v in r.to_dict().items():
            if isinstance(v, float):
                assert back.to_dict()[k] == v
        with pytest.raises(FileExistsError):
            r.to_hdf5(path, overwrite=False)


# --------------------------------------------------------------------------- user laws everywhere
def _coas_mpmath(law, alpha, guess):
    """The COAS pair of a law from 40-digit arithmetic, independent of the package's derivations:
    w(h) = h^2 W(I1 = lam^2 + 2/lam), P = (2 + E')/(2h), T = 2h + E - P h^2, E = (w + 3h^2/2)/alpha."""
    mpmath.mp.dps = 40
    c2 = mpmath.mpf(law.c2)
    a = mpmath.mpf(alpha)

    def E(h):
        lam = 1 / h**2
        i1 = lam**2 + 2 / lam
        W = (i1 - 3) / 2 + c2 * (i1 - 3) ** 2
        return (h**2 * W + mpmath.mpf(3) / 2 * h**2) / a

    P = lambda h: (2 + mpmath.diff(E, h)) / (2 * h)  # noqa: E731
    T = lambda h: 2 * h + E(h) - P(h) * h**2  # noqa: E731
    h1, h2 = mpmath.findroot(lambda x, y: [P(x) - P(y), T(x) - T(y)], guess)
    return float(h1), float(h2)


def test_user_law_runs_the_phase_map_through_module_class(tmp_path):
    out = tmp_path / "pm.h5"
    cmd = [sys.executable, "-m", "capelastic", "phase-map", "--material", "user_laws:Yeoh", "--param", "c2=0.05",
           "--n-alpha", "4", "--alpha-range", "20", "200", "--dynamics-alpha", "-o", str(out), "--plot",
           str(tmp_path / "pm.png"), "--json"]
    r = subprocess.run(cmd, capture_output=True, text=True, env=_env(), timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    d = json.loads(r.stdout)
    assert d["material"]["type"] == "Yeoh" and d["material"]["c2"] == 0.05
    import h5py

    with h5py.File(out) as f:
        alpha = np.array(f["coas/alpha"])
        h1, h2 = np.array(f["coas/h1"]), np.array(f["coas/h2"])
        hsel = np.array(f["selected/h_max"])
    assert np.all(np.isfinite(hsel)) and hsel.size == 4
    law = user_laws.Yeoh(0.05)
    i = int(np.argmin(np.abs(alpha - 50.0)))
    ref = _coas_mpmath(law, alpha[i], (h1[i], h2[i]))
    assert h1[i] == pytest.approx(ref[0], rel=1e-12) and h2[i] == pytest.approx(ref[1], rel=1e-12)
    # and in process: the same class through ce.phase_map and a sweep over its own parameter
    from capelastic.studies.sweeps import study_coexistence

    res = ce.sweep(study_coexistence, {"alpha": [50.0], "material": ["user_laws:Yeoh"], "c2": [0.05, 0.1]})
    assert res.column("h1")[0] == pytest.approx(ce.SlenderModel(law, 50.0).coexistence().h1, rel=1e-15)
    with pytest.raises(ValueError, match=r"parameter\(s\) \['Jm'\] do not apply"):
        ce.sweep(study_coexistence, {"alpha": [50.0], "material": ["user_laws:Yeoh"], "Jm": [1.0]})


def test_cli_rejects_parameters_the_law_does_not_have(capsys):
    from capelastic.cli import main

    assert main(["coexistence", "--alpha", "20", "--Jm", "10"]) == 2
    assert "has no parameter(s) ['Jm']" in capsys.readouterr().err
    assert main(["coexistence", "--alpha", "20", "--material", "gent", "--param", "ratio=1"]) == 2
    assert main(["coexistence", "--alpha", "20", "--material", "no.such.module:Law"]) == 2
    assert main(["coexistence", "--alpha", "20", "--material", "gent", "--param", "Jm=12", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["material"]["Jm"] == 12.0


# --------------------------------------------------------------------------- compiled once
def test_generic_numerics_compile_once_for_every_law(tmp_path):
    """A new law compiles only its own small kernel modules: every generic compiled routine it runs
    (quadrature, roots, coexistence, time stepper, controller) is loaded from numba's cache."""
    code = textwrap.dedent("""
        import json, sys
        import attrs
        import capelastic as ce
        from capelastic import codegen
        import capelastic.numerics.quadrature as Q, capelastic.numerics.bdf2 as B, capelastic.numerics.roots as R
        from capelastic.models import slender_dynamics as SD

        @attrs.define(frozen=True)
        class Fresh(ce.Material):  # a law this process (and its kernel cache) has never seen
            c3: float = 0.01
            def strain_energy(self, I1, I2, c3):
                return (I1 - 3) / 2 + c3 * (I1 - 3) ** 3

        def run(law):
            m = ce.SlenderModel(law, 40.0)
            m.coexistence_profile(); s = m.selected_state(1.0)
            m.evolve(Oh=1.0, length=s.wavelength, n=32, mode=1, t_end=2.0, output=None, progress=False)
        fns = [Q.assemble, Q.eval_profile, R.brent, B.advance_compiled, SD.rhs, SD.jacobian]
        misses = lambda: {f.__name__: sum(f.stats.cache_misses.values()) for f in fns}
        run(ce.NeoHookean())
        before = misses()
        n_ev = len(codegen.EVENTS)
        run(Fresh())
        print(json.dumps({"before": before, "after": misses(), "events": codegen.EVENTS[n_ev:]}))
    """)
    # first process: warms numba's cache of the generic routines (if the session has not yet)
    subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=900,
                   env=_env(CAPELASTIC_CACHE_DIR=str(tmp_path / "a")))
    # second process: a kernel cache cold for every law
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=900,
                       env=_env(CAPELASTIC_CACHE_DIR=str(tmp_path / "b")))
    assert r.returncode == 0, r.stderr[-3000:]
    d = json.loads(r.stdout)
    assert all(v == 0 for v in d["before"].values()) and d["after"] == d["before"]
    assert {e["kind"] for e in d["events"]} == {"slender-uniform", "slender-profile", "slender-dynamics"}
    assert all(e["action"] == "compiled" for e in d["events"])  # the law's own kernels, and only those
