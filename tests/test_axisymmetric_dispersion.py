"""Full axisymmetric linear stability (issue 4): collocation eigenproblem against the exact
Kelvin-Voigt viscous-jet relation, limits (Rayleigh, Stokes, onset alpha = 6, slender law),
material independence from a sympy linearisation, eigenfunctions, bad input, CLI."""

import json
import math

import attrs
import numpy as np
import pytest
import scipy.special as ss
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

import capelastic as ce
from capelastic.errors import ConvergenceError
from capelastic.models.axisymmetric import G_SYMBOLS, AxisymmetricModel
from capelastic.solvers.axisymmetric import stability as eigen
from capelastic.solvers.axisymmetric.exact_dispersion import (dispersion_function, exact_cutoff, exact_fastest_mode,
                                                 exact_growth_rate, marginal_alpha_exact, rayleigh_growth_rate,
                                                 slender_growth_rate, stokes_growth_rate)
from capelastic.numerics.chebyshev import RadialGrid, cheb


@attrs.define(frozen=True)
class ExpI2(ce.Material):
    """A user law depending on I1 and I2 (unit initial shear modulus)."""

    b: float = 0.8

    def strain_energy(self, I1, I2, b):
        return (sp.exp(b * (I1 - 3)) - 1) / (4 * b) + (I2 - 3) / 4


_MODELS = {}


def model(alpha, material=None):
    material = material or ce.NeoHookean()
    key = (alpha, material)
    if key not in _MODELS:
        _MODELS[key] = AxisymmetricModel(material, alpha)
    return _MODELS[key]


def _unambiguous(q, alpha, Oh, w_exact):
    """Where the capillary branch is a well separated eigenvalue: growing (q < q_m), a liquid, or a
    viscous solid not yet at the Kelvin-Voigt accumulation point omega = -1/(alpha Oh)."""
    if math.isinf(alpha):
        return np.ones(q.shape, dtype=bool)
    ok = q < exact_cutoff(alpha)
    if Oh > 0:
        ok |= w_exact.real > 0.8 * (-1.0 / (alpha * Oh))
    return ok


# ---------------------------------------------------------------------------- spectral parts
def test_cheb_differentiates_polynomials_exactly():
    D, x = cheb(9)
    for k in range(10):
        assert np.allclose(D @ x**k, k * x ** max(k - 1, 0) * (k > 0), atol=1e-12)


def test_parity_grid_derivatives_and_interpolation():
    g = RadialGrid(12)
    r = g.r
    assert r[0] == 1.0 and np.all(r > 0)
    f_even, f_odd = np.cosh(2 * r), np.sinh(2 * r)
    assert np.allclose(g.De @ f_even, 2 * np.sinh(2 * r), atol=1e-11)
    assert np.allclose(g.Do @ f_odd, 2 * np.cosh(2 * r), atol=1e-11)
    assert np.allclose(g.D2e @ f_even, 4 * f_even, atol=1e-9)
    assert np.allclose(g.DeT @ np.linalg.solve(g.Te, f_even), 2 * np.sinh(2 * r), atol=1e-11)
    rn = np.linspace(-1, 1, 7)
    assert np.allclose(g.interpolate(f_odd, "odd", rn), np.sinh(2 * rn), atol=1e-12)


# ---------------------------------------------------------------------------- exact relation
def test_exact_residual_matches_chandrasekhar_form_in_high_precision():
    """The cancellation-free H(omega) equals the textbook relation (mpmath, 40 digits), including
    tiny omega and large Oh where the textbook form loses every digit in double precision."""
    mp = pytest.importorskip("mpmath")
    mp.mp.dps = 40
    for w, q, a, Oh in [(0.3 + 0.1j, 0.5, 10.0, 1.0), (1e-7, 0.7, 20.0, 0.5), (0.02, 0.3, 1e4, 0.0),
                        (2 + 1j, 1.1, 50.0, 0.1), (1e-4, 0.4, math.inf, 300.0)]:
        W, Q = mp.mpc(w), mp.mpf(q)
        K = Oh * W + (0 if math.isinf(a) else 1 / mp.mpf(a))
        nu = K / W
        l = mp.sqrt(Q * Q + W / nu)
        I0, I1 = (lambda x: mp.besseli(0, x)), (lambda x: mp.besseli(1, x))
        I1p = lambda x: I0(x) - I1(x) / x  # noqa: E731
        f = (W * W + 2 * nu * W * Q * Q * (I1p(Q) / I0(Q) - 2 * Q * l / (Q * Q + l * l) * I1(Q) / I0(Q) * I1p(l) / I1(l))
             - Q * I1(Q) / I0(Q) * (1 - Q * Q) * (l * l - Q * Q) / (l * l + Q * Q))
        ref = complex(f * (2 * Q * Q * K + W * W) / (W * W))
        H, dH = dispersion_function(w, q, a, Oh)
        assert abs(H - ref) <= 1e-13 * abs(ref)
        h = 1e-5 * max(abs(w), 1e-2)
        fd = (dispersion_function(w + h, q, a, Oh)[0] - dispersion_function(w - h, q, a, Oh)[0]) / (2 * h)
        assert abs(dH - fd) <= 1e-6 * abs(dH)


def test_rayleigh_inviscid_jet():
    q = np.array([0.1, 0.4, 0.697, 0.95, 1.1])
    ref = np.sqrt((q * ss.iv(1, q) / ss.iv(0, q) * (1 - q * q)).astype(complex))
    assert np.allclose(rayleigh_growth_rate(q), ref, rtol=1e-14)
    w = model(math.inf).growth_rate(q, 0.0, return_complex=True)
    assert np.max(np.abs(w - ref) / np.abs(ref)) < 1e-12
    # the liquid jet's fastest mode (Rayleigh: q* = 0.697, omega* = 0.3433)
    from scipy.optimize import minimize_scalar

    r = minimize_scalar(lambda x: -rayleigh_growth_rate(x).real[()], bounds=(0.3, 0.9), method="bounded",
                        options={"xatol": 1e-12})
    fm = model(math.inf).fastest_mode(0.0)
    assert abs(fm.q - r.x) < 1e-6 and abs(fm.omega + r.fun) < 1e-12 * fm.omega
    assert abs(fm.q - 0.697) < 1e-3 and abs(fm.omega - 0.3433) < 1e-4


def test_stokes_limit_of_the_full_problem():
    """Oh*omega -> K_S(q) = (1-q^2)/(2[q^2 I0^2/I1^2 - 1 - q^2]) as Oh -> inf, inertia correcting at
    O(Oh^-2) (fitted); K_S = (1-q^2)/6 + O(q^4) for long waves (the Stokes thread, fitted)."""
    q = 0.5
    Ohs = np.array([10.0, 20.0, 40.0, 80.0])
    ks = stokes_growth_rate(q, math.inf, 1.0)
    d = [abs(Oh * model(math.inf).growth_rate(q, Oh) - ks) / ks for Oh in Ohs]
    slope = np.polyfit(np.log(Ohs), np.log(d), 1)[0]
    assert -2.1 < slope < -1.9
    R = ss.iv(1, q) / ss.iv(0, q)
    assert abs(ks - (1 - q * q) / (2 * (q * q / R**2 - 1 - q * q))) < 1e-15
    qs = np.array([1e-3, 2e-3, 4e-3])
    d = np.abs(stokes_growth_rate(qs, math.inf, 1.0) - (1 - qs**2) / 6)
    assert np.polyfit(np.log(qs), np.log(d), 1)[0] == pytest.approx(4.0, abs=0.1)
    # the closed form stays exact where the textbook relation has cancelled every digit
    for Oh in (1e4, 1e6, 1e8):
        w = exact_growth_rate(np.array([0.2, 0.5]), 20.0, Oh)
        assert np.allclose(w, stokes_growth_rate(np.array([0.2, 0.5]), 20.0, Oh), rtol=max(10 / Oh**2, 1e-13))
    # with elasticity: omega = (K_S - 1/alpha)/Oh, the full problem at Oh = 1e3 within O(Oh^-2)
    w = model(20.0).growth_rate(0.3, 1e3)
    assert abs(w - stokes_growth_rate(0.3, 20.0, 1e3)) < 1e-5 * abs(w)
    assert abs(exact_growth_rate(0.3, 20.0, 1e3) - w) < 1e-10 * abs(w)


# ---------------------------------------------------------------------------- collocation vs exact
@pytest.mark.parametrize("alpha", [6.5, 10.0, 50.0, 1e4, math.inf])
@pytest.mark.parametrize("Oh", [0.0, 0.1, 1.0, 10.0])
def test_collocation_matches_exact_relation(alpha, Oh):
    q = np.linspace(0.01, 1.19, 25)
    wc = model(alpha).growth_rate(q, Oh, return_complex=True)
    we = exact_growth_rate(q, alpha, Oh, return_complex=True)
    ok = _unambiguous(q, alpha, Oh, we)
    assert ok.sum() >= 5
    rel = np.abs(wc - we)[ok] / np.abs(we)[ok]
    assert rel.max() < 1e-10
    if Oh > 0 or math.isinf(alpha):
        # everywhere, also where branches crowd: each collocation eigenvalue is a root of the exact
        # relation.  (Not for inviscid solids past q_m: there the mode oscillates like J1(|l| r),
        # |l| ~ sqrt(alpha)|omega|, among a dense set of undamped shear waves.)
        wn = exact_growth_rate(q, alpha, Oh, guess=wc, return_complex=True)
        assert np.max(np.abs(wn - wc) / np.abs(wc)) < 1e-10


def test_viscous_liquid_through_the_capillary_cutoff():
    """A liquid crosses omega = 0 exactly at q = 1; the pencil carries only the surface
    displacement for liquids, so no spurious degenerate eigenvalue sits there."""
    q = np.array([0.98, 0.99, 1.0, 1.01, 1.02])
    for Oh in (0.05, 2.0):
        wc = model(math.inf).growth_rate(q, Oh, return_complex=True)
        we = exact_growth_rate(q, math.inf, Oh, return_complex=True)
        assert abs(wc[2]) < 1e-13 and abs(we[2]) < 1e-13
        k = np.arange(5) != 2
        assert np.max(np.abs(wc - we)[k] / np.abs(we)[k]) < 1e-10
        assert np.all(np.diff(wc.real) < 0)
    mode = model(math.inf).eigenmode(0.6, 1.0)
    assert mode.U[0] == pytest.approx(1.0) and np.allclose(mode.Vr, mode.omega * mode.U)


@settings(max_examples=12, deadline=None)
@given(la=st.floats(math.log(6.05), math.log(1e4)), Oh=st.floats(0.0, 10.0), frac=st.floats(0.02, 0.98))
def test_growing_band_random_parameters(la, Oh, frac):
    alpha = math.exp(la)
    q = frac * exact_cutoff(alpha)
    wc = model(alpha).growth_rate(q, Oh)
    we = exact_growth_rate(q, alpha, Oh)
    assert wc > 0 and abs(wc - we) < 1e-10 * we


def test_spectral_convergence_in_chebyshev_points():
    """A soft inviscid solid (alpha = 1e4, Oh = 0) has a boundary layer of width 1/l ~ 1/33: the
    error falls geometrically with n (log error linear in n, fitted), not algebraically."""
    q, alpha, Oh = 0.6, 1e4, 0.0
    we = exact_growth_rate(q, alpha, Oh)
    ns = np.arange(8, 19, 2)
    err = np.array([abs(model(alpha).growth_rate(q, Oh, n=int(n)) - we) / we for n in ns])
    slope, icpt = np.polyfit(ns, np.log10(err), 1)
    assert slope < -0.45  # more than 0.45 decades per point
    resid = np.log10(err) - (slope * ns + icpt)
    assert np.max(np.abs(resid)) < 0.6  # geometric, not algebraic: a straight line in n
    assert abs(model(alpha).growth_rate(q, Oh) - we) < 1e-12 * we  # default n


# ---------------------------------------------------------------------------- onset, slender law
def test_onset_alpha_six_and_marginal_curve():
    m = model(10.0)
    qs = np.array([0.005, 0.01, 0.02, 0.04])
    am = m.marginal_alpha(qs)
    assert np.allclose(am, marginal_alpha_exact(qs), rtol=1e-11)
    assert np.polyfit(np.log(qs), np.log(am - 6.0), 1)[0] == pytest.approx(2.0, abs=0.02)
    assert abs(am[0] - 6.0) < 1e-3
    assert m.marginal_alpha(0.5) == pytest.approx(marginal_alpha_exact(0.5), rel=1e-11)
    # below the onset every wavenumber decays, above it long waves grow
    q = np.array([0.02, 0.1, 0.3])
    assert np.all(model(5.9).growth_rate(q, 1.0) < 0)
    assert np.all(model(6.1).growth_rate(q[:1], 1.0) > 0)
    # the cut-off of the full model: zero growth exactly there
    qm = eigen.cutoff(m)
    assert qm == pytest.approx(exact_cutoff(10.0), rel=1e-10)
    assert abs(m.growth_rate(qm, 1.0)) < 1e-12


def test_slender_law_at_small_q():
    """eq:dispersion is the long-wave limit: relative difference ~ q^2 (fitted exponent)."""
    qs = np.array([0.005, 0.01, 0.02, 0.04])
    for alpha, Oh in [(10.0, 1.0), (50.0, 0.1)]:
        wf = model(alpha).growth_rate(qs, Oh)
        ws = slender_growth_rate(qs, alpha, Oh).real
        d = np.abs(wf - ws) / ws
        assert np.polyfit(np.log(qs), np.log(d), 1)[0] == pytest.approx(2.0, abs=0.1)
        assert d[-1] < 1e-3


def test_fastest_mode_full_against_exact():
    for alpha, Oh in [(10.0, 1.0), (1000.0, 0.1)]:
        fm = model(alpha).fastest_mode(Oh)
        q_e, w_e, qm_e = exact_fastest_mode(alpha, Oh)
        assert fm.q == pytest.approx(q_e, rel=1e-6)
        assert fm.omega == pytest.approx(w_e, rel=1e-10)
        assert fm.q_m == pytest.approx(qm_e, rel=1e-10)
        assert fm.wavelength == pytest.approx(2 * math.pi / fm.q)
    with pytest.raises(ce.NoSolutionError, match="alpha"):
        model(5.0).fastest_mode(1.0)


# ---------------------------------------------------------------------------- materials
def test_linearisation_is_derived_and_material_independent():
    """Every law with unit initial shear modulus gives the same dispersion.  The tangent comes from
    sympy (d sigma(I + eps G)/d eps at eps = 0) and differs between laws in its (div u) I part,
    which incompressibility removes -- so the agreement is a real check, not mu = 1 by fiat."""
    mats = [ce.NeoHookean(), ce.Gent(Jm=3.0), ce.MooneyRivlin(ratio=0.7), ExpI2(b=0.8)]
    q = np.array([0.1, 0.3, 0.5, 0.7])
    ref = None
    lam = []
    for mat in mats:
        m = AxisymmetricModel(mat, 10.0)
        # the compiled tangent equals the symbolic linearisation of stresses(material, I + eps G, p)
        lin = m.linearised_stress_expr()
        subs = dict(zip(m.material.parameter_symbols, m.material.parameters.values()))
        comps = [lin[0, 0], lin[1, 1], lin[2, 2], lin[0, 2]]
        for a, expr in enumerate(comps):
            for k, G in enumerate(G_SYMBOLS):
                c = float(sp.diff(expr, G).subs(subs))
                assert c == pytest.approx(m.stiffness[a, k], abs=1e-13)
        assert m.shear_modulus == pytest.approx(1.0, abs=1e-13)
        lam.append(m.stiffness[0, 3])  # d sigma_rr / d G_zz: the (div u) I coefficient
        w = m.growth_rate(q, 1.0)
        if ref is None:
            ref = w
        else:
            assert np.max(np.abs(w - ref) / np.abs(ref)) < 1e-12
    assert lam[0] == 0.0 and abs(lam[1]) > 0.1 and abs(lam[3]) > 0.1


# ---------------------------------------------------------------------------- eigenfunctions
def test_eigenmode_matches_bessel_solution():
    """u_r = A q I1(qr) + B I1(l r) with B/A = -2q^3 I1(q)/((q^2+l^2) I1(l)) (the closed form's mode)."""
    q, alpha, Oh = 0.45, 20.0, 0.5
    mode = model(alpha).eigenmode(q, Oh)
    w = mode.omega
    assert abs(w - exact_growth_rate(q, alpha, Oh)) < 1e-10 * abs(w)
    K = Oh * w + 1 / alpha
    l = np.sqrt(q * q + w * w / K)
    BA = -2 * q**3 * ss.iv(1, q) / ((q * q + l * l) * ss.iv(1, l))
    r = np.linspace(0.05, 1.0, 9)
    U = q * ss.iv(1, q * r) + BA * ss.iv(1, l * r)
    U = U / U[-1]
    got = mode.at(r)
    assert np.max(np.abs(got["U"] - U)) < 1e-9
    assert np.allclose(got["Vr"], w * got["U"], atol=1e-9)
    assert mode.U[0] == pytest.approx(1.0)  # eta = U(1) = 1
    g = model(alpha).grid(mode.n)
    div = g.Do @ mode.U.real + mode.U.real / g.r + q * mode.W.real
    assert np.max(np.abs(div)) < 1e-9
    assert abs(mode.Trz[0]) < 1e-12 and abs(mode.Trr[0] - (1 - q * q)) < 1e-10


def test_spectrum_contains_the_branch_and_is_sorted():
    w = model(10.0).spectrum(0.3, 1.0)
    assert np.all(np.diff(w.real) <= 0)
    g = model(10.0).growth_rate(0.3, 1.0)
    assert np.min(np.abs(w - g)) < 1e-8 * g


# ---------------------------------------------------------------------------- bad input
def test_bad_input_names_parameter_value_and_range():
    m = model(10.0)
    with pytest.raises(ValueError, match=r"Oh=-0\.5.*0 <= Oh"):
        m.growth_rate(0.3, -0.5)
    with pytest.raises(ValueError, match=r"q=0\.0.*0 < q"):
        m.growth_rate([0.3, 0.0], 1.0)
    with pytest.raises(ValueError, match=r"q=-1\.0.*0 < q"):
        exact_growth_rate(-1.0, 10.0, 1.0)
    with pytest.raises(ValueError, match=r"n=3.*4 <= n <= 400"):
        m.growth_rate(0.3, 1.0, n=3)
    with pytest.raises(ValueError, match=r"alpha=-2.*0 < alpha <= inf"):
        AxisymmetricModel(ce.NeoHookean(), -2)
    with pytest.raises(ValueError, match=r"Oh=nan"):
        exact_growth_rate(0.3, 10.0, float("nan"))
    with pytest.raises(ValueError, match=r"q=1\.5.*0 < q < 1"):
        m.marginal_alpha(1.5)


def test_exact_newton_failure_raises_convergence_error():
    # starting exactly on the Kelvin-Voigt point K = 0 the relation is singular
    with pytest.raises(ConvergenceError) as ei:
        exact_growth_rate(0.5, 10.0, 1.0, guess=-0.1)
    assert "omega" in ei.value.diagnostics


# ---------------------------------------------------------------------------- CLI
def test_cli_dispersion_json(capsys, tmp_path):
    from capelastic.cli import main

    assert main(["dispersion", "--alpha", "10", "--Oh", "1", "--q", "0.2", "0.5", "--exact", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["model"] == "axisymmetric"
    assert np.allclose(out["omega"], exact_growth_rate(np.array([0.2, 0.5]), 10.0, 1.0), rtol=1e-10)
    assert np.allclose(out["omega"], out["omega_exact"], rtol=1e-10)
    assert main(["dispersion", "--alpha", "10", "--Oh", "1", "--q", "0.2", "--model", "slender", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["omega"][0] == pytest.approx(slender_growth_rate(0.2, 10.0, 1.0).real[()], rel=1e-12)
    png = tmp_path / "d.png"
    assert main(["dispersion", "--alpha", "inf", "--Oh", "0", "--q", "0.3", "0.6", "--plot", str(png), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert png.stat().st_size > 1000 and out["alpha"] == "inf"
    assert np.allclose(out["omega"], rayleigh_growth_rate(np.array([0.3, 0.6])).real, rtol=1e-12)
    assert main(["dispersion", "--alpha", "10", "--Oh", "-1"]) == 2
    assert "Oh=-1.0" in capsys.readouterr().err


# ---------------------------------------------------------------------------- example
def test_fig4_example_runs_and_full_matches_exact(tmp_path):
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "examples" / "fig4_dispersion.py"
    spec = importlib.util.spec_from_file_location("fig4_dispersion", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    out = tmp_path / "fig4.png"
    res = mod.main(str(out), nq=6)
    assert out.stat().st_size > 1000
    for alpha, r in res.items():
        assert r["check"] < 1e-10
        # eq:star (slender) is within 0.5% of the full fastest wavenumber: the paper's "excellent approximation"
        assert r["fastest"].q == pytest.approx(r["q_star_slender"], rel=5e-3)
