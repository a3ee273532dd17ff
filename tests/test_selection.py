"""Dynamical selection: period 2 pi/q*, the cylinder's volume, conservation, limits alpha -> 6+
(COAS at onset) and alpha -> inf (bead asymptote), conditioning of exponentially long strings."""

import math

import mpmath
import numpy as np
import pytest

import capelastic as ce
from capelastic.solvers.slender.dispersion import fastest_mode


@pytest.mark.parametrize("alpha", [6.05, 8.0, 20.0, 100.0, 1e3, 1e4, 1e5])
def test_selected_state_has_fastest_wavelength_and_cylinder_volume(alpha):
    m = ce.SlenderModel(ce.NeoHookean(), alpha=alpha)
    s = m.selected_state(1.0)
    fm = fastest_mode(m, 1.0)
    assert s.wavelength == pytest.approx(2 * math.pi / fm.q, rel=1e-14)
    p = s.profile
    # the profile's own period and volume (independent: composite quadrature of h(z)^2)
    assert p.wavelength == pytest.approx(s.wavelength, rel=1e-12)
    assert p.volume_between(0.0, p.wavelength, n=6400) == pytest.approx(s.wavelength, rel=1e-10)
    z = np.linspace(0, p.wavelength, 1601)
    assert np.max(np.abs(p.T(z) / p.Tbar - 1)) < 1e-11
    assert np.max(np.abs(p.pbar_of(z) / p.pbar - 1)) < 1e-10
    # the string follows the COAS thread (paper: 'the minimum thickness closely follows h1')
    co = m.coexistence()
    assert s.h_min == pytest.approx(co.h1, rel=0.03)
    assert s.h_max <= co.h2


def test_large_alpha_bead_tends_to_bead_asymptote():
    R = ce.bead_asymptote(1.0)
    alphas = [1e3, 1e4, 1e5, 1e6]
    err = [abs(ce.SlenderModel(ce.NeoHookean(), alpha=a).selected_state(1.0).h_max - R) for a in alphas]
    assert np.all(np.diff(err) < 0)
    assert err[-1] / R < 0.01
    # and the bead becomes a sphere
    assert ce.SlenderModel(ce.NeoHookean(), alpha=1e6).selected_state(1.0).sphericity > 0.99


def test_selection_radius_formula_is_the_large_alpha_limit():
    for Oh in (0.5, 1.0, 4.0):
        assert ce.selection_radius(1e12, Oh) == pytest.approx(ce.bead_asymptote(Oh), rel=1e-10)


def test_near_onset_state_tends_to_the_coas_pair_at_alpha_6():
    co6 = ce.SlenderModel(ce.NeoHookean(), alpha=6.0).coexistence()
    errs = []
    for a in (6.2, 6.05, 6.01):
        s = ce.SlenderModel(ce.NeoHookean(), alpha=a).selected_state(1.0)
        assert s.regime == "coas" and s.sphericity == pytest.approx(0.5, abs=1e-3)
        errs.append(abs(s.h_min - co6.h1) + abs(s.h_max - co6.h2))
    assert np.all(np.diff(errs) < 0) and errs[-1] < 0.01


def test_string_is_exponentially_close_to_uniform_and_represented_exactly():
    # at alpha = 1e4 the string's tension excess is ~ e^-490: far below double precision, yet the
    # state is exact because the string is parametrised by log(eps)
    s = ce.SlenderModel(ce.NeoHookean(), alpha=1e4).selected_state(1.0)
    assert s.log_eps < -400 and s.regime == "bead"
    assert abs(s.volume_error) < 1e-12 and abs(s.wavelength_error) < 1e-12


def test_other_Oh_and_materials():
    sA = ce.SlenderModel(ce.NeoHookean(), alpha=50.0).selected_state(0.1)
    sB = ce.SlenderModel(ce.NeoHookean(), alpha=50.0).selected_state(10.0)
    assert sB.wavelength > sA.wavelength and sB.h_max > sA.h_max  # more viscous: longer waves, bigger beads
    g = ce.SlenderModel(ce.Gent(Jm=30.0), alpha=50.0).selected_state(1.0)
    assert abs(g.volume_error) < 1e-12


def test_below_onset_raises():
    with pytest.raises(ValueError):
        ce.SlenderModel(ce.NeoHookean(), alpha=5.9).selected_state(1.0)


from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402


@given(la=st.floats(math.log(6.02), math.log(1e5)), Oh=st.floats(0.0, 10.0),
       law=st.sampled_from(["nh", "gent", "mr"]), par=st.floats(0, 1))
@settings(max_examples=15)
def test_hypothesis_selected_state_exact_period_volume_and_conservation(la, Oh, law, par):
    a = math.exp(la)
    mat = {"nh": ce.NeoHookean(), "gent": ce.Gent(Jm=20 + 1e3 * par), "mr": ce.MooneyRivlin(ratio=2 * par)}[law]
    if a <= 1.003 * ce.onset(mat):
        return
    s = ce.SlenderModel(mat, alpha=a).selected_state(Oh)
    p = s.profile
    assert abs(s.volume_error) < 1e-11 and abs(s.wavelength_error) < 1e-11
    z = np.linspace(0, p.wavelength, 801)
    assert np.max(np.abs(p.T(z) / p.Tbar - 1)) < 1e-9
    assert np.max(np.abs(p.pbar_of(z) / p.pbar - 1)) < 1e-9


@pytest.mark.parametrize("Oh", [0.075, 0.08, 0.1])
def test_selected_state_near_the_regime_switch_has_its_period_and_volume(Oh):
    """alpha = 10 around Oh = 0.08, where the regime used to switch to "coas" with a bead top: the
    returned (pbar, Tbar) has, by a 40-digit quadrature between its turning points, the period
    2 pi/q* and the cylinder's volume (an independent route: no panel, no cluster map)."""
    s = ce.SlenderModel(ce.NeoHookean(), 10.0).selected_state(Oh)
    assert s.error_estimate <= s.tolerance
    mpmath.mp.dps = 40
    a, p, T = mpmath.mpf(10), mpmath.mpf(s.pbar), mpmath.mpf(s.Tbar)
    E = lambda h: (1 / (2 * h**2) + h**4) / a  # noqa: E731
    F = lambda h: 2 * h - T + E(h) - p * h**2  # noqa: E731
    r1 = mpmath.findroot(F, (mpmath.mpf(s.h_min) * (1 - mpmath.mpf("1e-3")), mpmath.mpf(s.h_min) * 1.02),
                         solver="anderson")
    r2 = mpmath.findroot(F, (mpmath.mpf(s.h_max) * mpmath.mpf("0.98"), mpmath.mpf(s.h_max) * (1 + mpmath.mpf("1e-3"))),
                         solver="anderson")

    def integrand(th, power):  # h = r1 + (r2 - r1) sin^2 th: both 1/sqrt singularities removed
        x = r1 + (r2 - r1) * mpmath.sin(th) ** 2
        Fx = F(x)
        if Fx <= 0:
            return mpmath.mpf(0)
        dh = 2 * (r2 - r1) * mpmath.sin(th) * mpmath.cos(th)
        return dh * (2 * x - Fx) / mpmath.sqrt(Fx * (4 * x - Fx)) * x**power

    nodes = [0, mpmath.mpf("1e-3"), mpmath.mpf("0.05"), mpmath.pi / 4, mpmath.pi / 2]
    L = 2 * mpmath.quad(lambda t: integrand(t, 0), nodes)
    V = 2 * mpmath.quad(lambda t: integrand(t, 2), nodes)
    assert float(r1) == pytest.approx(s.h_min, rel=1e-12) and float(r2) == pytest.approx(s.h_max, rel=1e-12)
    # conditioning: dL/dTbar ~ 1/eps (eps = e^log_eps): double-precision Tbar moves L by ~ 1e-16/eps
    tol = 1e-12 + 10 * 2.2e-16 / math.exp(s.log_eps)
    assert float(L) / s.wavelength - 1 == pytest.approx(0, abs=tol)
    assert float(V) / s.wavelength - 1 == pytest.approx(0, abs=tol)
