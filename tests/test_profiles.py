"""Equilibrium profiles: conservation of T and pbar along the profile, an independent mpmath
quadrature, exponential approach to plateaus, BOAS asymptotics, volumes, files, bad input."""

import math
import subprocess
import sys

import attrs
import mpmath as mp
import mpmath
import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import capelastic as ce
from capelastic.solvers.slender.coexistence import spinodal_radii


@attrs.define(frozen=True)
class Fung(ce.Material):
    """User law defined in the test file (exponential stiffening), normalised to mu = 1."""

    b: float = 0.01

    def strain_energy(self, I1, I2, b):
        import sympy as sp

        return (sp.exp(b * (I1 - 3)) - 1) / (2 * b)


def _conserved(prof, z):
    T = prof.T(z)
    P = prof.pbar_of(z)
    return np.max(np.abs(T / prof.Tbar - 1)), np.max(np.abs(P / prof.pbar - 1))


@pytest.mark.parametrize("alpha", [6.0, 10.08, 102.0, 997.0])
def test_front_conserves_T_and_pbar_and_joins_the_pair(alpha):
    m = ce.SlenderModel(ce.NeoHookean(), alpha=alpha)
    co = m.coexistence()
    f = m.coexistence_profile()
    w = f._window()
    z = np.linspace(-w, w, 1501)
    dT, dP = _conserved(f, z)
    assert dT < 1e-11 and dP < 1e-10
    assert f.h(np.array([-1e4]))[0] == pytest.approx(co.h1, rel=1e-14)
    assert f.h(np.array([1e4]))[0] == pytest.approx(co.h2, rel=1e-14)
    assert f.h(np.array([0.0]))[0] == pytest.approx(0.5 * (co.h1 + co.h2), rel=1e-12)
    assert np.all(np.diff(f.h(z)) >= 0)
    assert f.sphericity == 0.5
    assert f.error_estimate < 1e-12


def test_front_against_independent_mpmath_quadrature():
    # reference: closed-form neo-Hookean nd_T, the COAS pair and z(h) in 40-digit arithmetic
    mp.mp.dps = 40
    a = mp.mpf(102)
    m = ce.SlenderModel(ce.NeoHookean(), alpha=102.0)
    f = m.coexistence_profile()
    P = lambda h: 1 / h + (2 * h**2 - 1 / (2 * h**4)) / a  # noqa: E731
    Tu = lambda h: h + (1 / h**2 - h**4) / a  # noqa: E731
    h1, h2 = mp.findroot([lambda x, y: P(x) - P(y), lambda x, y: Tu(x) - Tu(y)], (mp.mpf(f.h_min), mp.mpf(f.h_max)))
    pb, T = P(h1), Tu(h1)

    def slope(h):
        D = T - (1 / (2 * h**2) + h**4) / a + pb * h**2
        return mp.sqrt((4 * h**2 - D**2) / D**2)

    hmid = (h1 + h2) / 2
    worst = 0.0
    for s in ["1e-6", "1e-3", "0.05", "0.3", "0.6", "0.9", "0.999", "0.999999"]:
        h = h1 + (h2 - h1) * mp.mpf(s)
        zref = mp.quad(lambda x: 1 / slope(x), [hmid, h])
        z = f.z_of(np.array([float(h)]))[0]
        # error in h at fixed z = slope * error in z
        worst = max(worst, float(slope(h)) * abs(z - float(zref)))
    assert worst < 1e-12


def test_exponential_approach_rate_is_sqrt_of_P_prime():
    # linearised nd_P about a plateau c: delta'' = P'(c) delta (an independent route to the rate)
    m = ce.SlenderModel(ce.NeoHookean(), alpha=102.0)
    co = m.coexistence()
    f = m.coexistence_profile()
    k = m.kernels("uniform")
    for c, sgn in ((co.h1, 1), (co.h2, -1)):
        dh = c * np.array([1e-5, 1e-7])  # small enough to be linear, large enough for rounding
        z = f.z_of(c + sgn * dh)
        rate = abs(np.log(dh[1] / dh[0]) / (z[1] - z[0]))
        assert rate == pytest.approx(math.sqrt(k.dP(c, m.par)), rel=1e-4)
        # and h(z) follows back
        assert f.h(z) == pytest.approx(c + sgn * dh, rel=1e-13)


def _random_pair(m, u, v):
    """Admissible (pbar, Tbar) with fractions u, v in (0, 1): three uniform states of pressure
    pbar (thread, unstable, cylinder) and a tension between the larger outer one and the middle one."""
    hs1, hs2 = spinodal_radii(m)
    P1, P2 = m.uniform_pressure(hs1), m.uniform_pressure(hs2)
    pb = P2 + (P1 - P2) * (0.05 + 0.9 * u)
    from scipy.optimize import brentq

    lo, hi = 1e-6, 1e6
    if m.material.domain_expr() is not None:
        lo, hi = (x * (1 + s * 1e-9) for x, s in zip(m.admissible_range(), (1, -1)))
    P = m.uniform_pressure
    cs = [brentq(lambda x: P(x) - pb, a, b) for a, b in ((lo, hs1), (hs1, hs2), (hs2, hi))]
    T_lo = max(m.uniform_tension(cs[0]), m.uniform_tension(cs[2]))
    T_hi = m.uniform_tension(cs[1])
    return pb, T_lo + (T_hi - T_lo) * (0.02 + 0.96 * v)


@given(alpha=st.floats(6.0, 1e4), u=st.floats(0, 1), v=st.floats(0, 1),
       law=st.sampled_from(["nh", "gent", "mr"]), par=st.floats(0, 1))
@settings(max_examples=25)
def test_hypothesis_periodic_profiles_conserve_T_and_pbar(alpha, u, v, law, par):
    mat = {"nh": ce.NeoHookean(), "gent": ce.Gent(Jm=50 + 1e4 * par**2), "mr": ce.MooneyRivlin(ratio=2 * par)}[law]
    assume(alpha > 1.02 * ce.critical_point(mat).alpha_c)
    m = ce.SlenderModel(mat, alpha=alpha)
    pb, T = _random_pair(m, u, v)
    try:
        prof = m.profile(pb, T)
    except ce.NoSolutionError as exc:
        # the only admissible refusal: the surface would overhang (D <= 0) for this pair
        assert "overhang" in str(exc)
        return
    z = np.linspace(0, prof.wavelength, 801)
    dT, dP = _conserved(prof, z)
    assert dT < 1e-9 and dP < 1e-9
    # the turning points are the extremes and roots of h'^2
    h = prof.h(z)
    assert h.min() >= prof.h_min * (1 - 1e-12) and h.max() <= prof.h_max * (1 + 1e-12)
    assert prof.h(np.array([0.0]))[0] == pytest.approx(prof.h_min, rel=1e-10)
    assert prof.h(np.array([prof.wavelength / 2]))[0] == pytest.approx(prof.h_max, rel=1e-10)


def test_periodic_volume_and_z_of_round_trip():
    m = ce.SlenderModel(ce.MooneyRivlin(ratio=0.5), alpha=40.0)
    pb, T = _random_pair(m, 0.4, 0.3)
    prof = m.profile(pb, T)
    L = prof.wavelength
    assert prof.volume == pytest.approx(prof.volume_between(0.0, L, n=3200), rel=1e-11)
    z = np.linspace(0.01 * L, 0.49 * L, 97)
    assert np.max(np.abs(prof.z_of(prof.h(z)) - z)) < 1e-9
    assert np.max(np.abs(prof.z_of(prof.h(z + L / 2), branch="falling") - (z + L / 2))) < 1e-9
    # periodic and even
    assert np.allclose(prof.h(z), prof.h(z + L), rtol=1e-12)
    assert np.allclose(prof.h(z), prof.h(-z), rtol=1e-12)


def test_long_thread_near_double_root_keeps_accuracy():
    # tension a hair above the thread's: the thread turning point is a near-double root, handled as
    # a cluster with log(eps); the half period grows like |log eps| / rate
    m = ce.SlenderModel(ce.NeoHookean(), alpha=50.0)
    co = m.coexistence()
    pb = co.pbar * 1.05
    from capelastic.solvers.slender.profiles import _thread_state

    c = _thread_state(m, pb)
    rate = math.sqrt(m.kernels("uniform").dP(c, m.par))
    halves = []
    for eps in (1e-6, 1e-9, 1e-12):
        prof = m.profile(pb, m.uniform_tension(c) + eps)
        assert prof.data["lo"][0] == "cluster"
        z = np.linspace(0, prof.wavelength, 801)
        assert max(_conserved(prof, z)) < 1e-11
        halves.append(prof.wavelength / 2)
    # d(half period)/d(log eps) -> -1/(2 rate); corrections are O(sqrt(eps)) ~ 3e-5 at eps = 1e-9, and
    # eps itself carries the rounding of Tbar - T_u(c) (1e-16 / 1e-12 = 1e-4 in log eps)
    d = np.diff(halves) / np.diff(np.log([1e-6, 1e-9, 1e-12]))
    assert d[-1] == pytest.approx(-0.5 / rate, rel=1e-4)
    assert abs(d[-1] + 0.5 / rate) < abs(d[0] + 0.5 / rate)  # approached as eps -> 0


@pytest.mark.parametrize("pbar", [0.35, 0.6, 1.5])
def test_bead_family_fig2b_conservation_and_thread(pbar):
    m = ce.SlenderModel(ce.NeoHookean(), alpha=997.0)
    b = m.bead(pbar)
    z = np.linspace(-30, 30, 1201)
    assert max(_conserved(b, z)) < 1e-10
    # the thread is the thin uniform state of the bead's pressure, with the thread's tension
    assert m.uniform_pressure(b.h_min) == pytest.approx(pbar, rel=1e-13)
    assert b.Tbar == pytest.approx(m.uniform_tension(b.h_min), rel=1e-13)
    assert b.h(np.array([0.0]))[0] == pytest.approx(b.h_max, rel=1e-12)
    assert b.h(np.array([1e3]))[0] == pytest.approx(b.h_min, rel=1e-12)


def test_boas_asymptotics_thread_and_tension_approached_at_rate_one_third():
    # at fixed pbar: h_th = (2 alpha)^(-1/3) (1 + (pbar/3)(2 alpha)^(-1/3) + ...), T = 3 h_th0 (1 - ...)
    pbar = 0.5
    alphas = np.geomspace(1e3, 1e6, 4)
    dh, dT = [], []
    for a in alphas:
        b = ce.SlenderModel(ce.NeoHookean(), alpha=a).bead(pbar)
        h0 = (2 * a) ** (-1 / 3)
        dh.append(b.h_min / h0 - 1)
        dT.append(1 - b.Tbar / (3 * h0))
    for d in (dh, dT):
        assert np.polyfit(np.log(alphas), np.log(d), 1)[0] == pytest.approx(-1 / 3, abs=0.02)
    assert dh[-1] / (2 * alphas[-1]) ** (-1 / 3) == pytest.approx(pbar / 3, rel=0.02)


def test_beads_are_spheres_of_radius_two_over_pbar_when_small():
    # R << alpha^(1/3): capillarity dominates, kappa = 2/R = pbar, sphericity -> 1
    m = ce.SlenderModel(ce.NeoHookean(), alpha=1e6)
    sph = [m.bead(p).sphericity for p in (0.5, 1.0, 2.0)]
    b = m.bead(1.0)
    assert b.h_max == pytest.approx(2.0, rel=0.05)
    assert all(s > 0.9 for s in sph)


def test_bead_grows_into_the_cylinder_near_coexistence():
    m = ce.SlenderModel(ce.NeoHookean(), alpha=997.0)
    co = m.coexistence()
    ds = np.array([1e-4, 1e-6, 1e-8])
    hm = np.array([m.bead(co.pbar * (1 + d)).h_max for d in ds])
    # the top is a simple root next to the cylinder state: h2 - h_max ~ sqrt(pbar - pbar_coex)
    assert np.all(np.diff(hm) > 0)
    assert np.polyfit(np.log(ds), np.log(co.h2 - hm), 1)[0] == pytest.approx(0.5, abs=0.02)
    assert m.bead(co.pbar * 1.0001).sphericity == pytest.approx(0.5, abs=0.02)


@pytest.mark.parametrize("material", [ce.Gent(Jm=30.0), ce.MooneyRivlin(ratio=1.0), Fung(0.005)])
def test_other_laws_and_a_user_law_through_profiles(material):
    m = ce.SlenderModel(material, alpha=60.0)
    f = m.coexistence_profile()
    w = f._window()
    assert max(_conserved(f, np.linspace(-w, w, 801))) < 1e-10
    co = m.coexistence()
    b = m.bead(co.pbar + 0.3 * (m.uniform_pressure(co.spinodal[0]) - co.pbar))
    assert max(_conserved(b, np.linspace(-20, 20, 801))) < 1e-10


def test_hdf5_round_trip(tmp_path):
    import h5py

    m = ce.SlenderModel(ce.Gent(Jm=40.0), alpha=80.0)
    pb, T = _random_pair(m, 0.5, 0.5)
    prof = m.profile(pb, T)
    p = tmp_path / "p.h5"
    prof.to_hdf5(p)
    back = ce.Profile.from_hdf5(p)
    z = np.linspace(0, prof.wavelength, 101)
    assert np.array_equal(back.h(z), prof.h(z))
    assert back.material == prof.material and back.alpha == prof.alpha
    with h5py.File(p) as f:
        assert f["h"].attrs["units"] == "h0" and f["z"].attrs["units"] == "h0"
        for key in ("capelastic_version", "created", "material", "material_parameters", "alpha", "pbar", "Tbar"):
            assert key in f.attrs
    with pytest.raises(ce.CheckpointError, match="not a readable HDF5|not a capelastic"):
        bad = tmp_path / "bad.h5"
        bad.write_bytes(b"not hdf5")
        ce.Profile.from_hdf5(bad)


def test_no_profile_for_bad_constants():
    m = ce.SlenderModel(ce.NeoHookean(), alpha=50.0)
    co = m.coexistence()
    with pytest.raises(ce.NoSolutionError, match=r"pbar=.*Tbar="):
        m.profile(co.pbar, 10.0)  # tension far above every uniform state: no turning points
    with pytest.raises(ce.NoSolutionError, match="coexistence pressure|solitary bead"):
        m.bead(0.5 * co.pbar)
    with pytest.raises(ValueError, match="pbar"):
        m.profile(float("nan"), 0.5)


def test_statics_compile_nothing_for_dynamics(tmp_path):
    code = ("import capelastic as ce\nfrom capelastic import codegen\n"
            "m = ce.SlenderModel(ce.NeoHookean(), alpha=20.0)\n"
            "m.coexistence_profile(); m.bead(m.coexistence().pbar * 1.1)\n"
            "print(sorted({e['kind'] for e in codegen.EVENTS}))\nprint(sorted(m.derived))\n")
    env = {"CAPELASTIC_CACHE_DIR": str(tmp_path), "PATH": "/usr/bin:/bin"}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True).stdout
    kinds, derived = out.strip().splitlines()
    assert kinds == "['slender-profile', 'slender-uniform']"
    assert "dynamics" not in derived and "eigen" not in derived


def test_pbar_is_the_constant_and_callable_along_the_profile():
    f = ce.SlenderModel(ce.NeoHookean(), alpha=102.0).coexistence_profile()
    z = np.linspace(-3, 10, 50)
    assert isinstance(f.pbar, float)
    assert np.allclose(f.pbar(z), float(f.pbar), rtol=1e-11)
    assert np.array_equal(f.pbar(z), f.pbar_of(z))


@pytest.mark.parametrize("rel", [1e-6, 1e-9, 1e-12])
def test_bead_close_to_the_coexistence_pressure_matches_mpmath(rel):
    """Near pbar_COAS the bead is a long cylinder whose top is a near-double root: carried as a
    cluster, its error estimate stays small (instead of growing like 1/sqrt(rel)) and h is right to
    what double precision can resolve.  Reference: 40 digits for the exact problem of the given
    double pbar (thread, tension and top from pbar), with its condition number
    kappa = |d h_top/d pbar| pbar / h_top (the top moves ~1e6 times faster than pbar at rel = 1e-12)."""
    m = ce.SlenderModel(ce.NeoHookean(), 102.0)
    co = m.coexistence()
    pb = co.pbar * (1 + rel)
    b = m.bead(pb)
    assert b.error_estimate < 1e-12
    mpmath.mp.dps = 40
    a = mpmath.mpf(102)
    P = lambda h: 1 / h + (2 * h**2 - 1 / (2 * h**4)) / a  # noqa: E731
    Tu = lambda h: h + (1 / h**2 - h**4) / a  # noqa: E731
    E = lambda h: (1 / (2 * h**2) + h**4) / a  # noqa: E731  (neo-Hookean, with the 3/2 h^2 offset)

    def top(p):
        hth = mpmath.findroot(lambda h: P(h) - p, mpmath.mpf(b.h_min))
        c = mpmath.findroot(lambda h: P(h) - p, mpmath.mpf(co.h2))  # the cylinder state: F's local minimum
        T = Tu(hth)
        F = lambda h: 2 * h - T + E(h) - p * h**2  # noqa: E731
        # the top is the root of F just below c (bracketed: the other root lies just above c)
        return mpmath.findroot(F, (c - mpmath.mpf("0.5"), c), solver="anderson"), F

    p = mpmath.mpf(pb)
    htop, F = top(p)
    dp = p * mpmath.mpf(10) ** -25
    kappa = float(abs((top(p + dp)[0] - htop) / dp) * p / htop)
    allowed = 1e-13 + 50 * kappa * 2.2e-16
    assert abs(float(htop) - b.h_max) < allowed * b.h_max

    def zref(h):  # z of the rising branch, top at z = 0; h = htop - s^2 removes the 1/sqrt singularity
        def dz(s):
            x = htop - s * s
            Fx = F(x)
            if Fx <= 0:  # nodes within the 40-digit root's own error of the endpoint (s < 1e-18)
                return mpmath.mpf(0)
            return 2 * s * (2 * x - Fx) / mpmath.sqrt(Fx * (4 * x - Fx))

        S = mpmath.sqrt(htop - h)
        return -mpmath.quad(dz, [0, S / 2, S])

    worst = 0.0
    for zv in (-0.5, -2.0, -6.0):
        hv = float(b.h(np.array([zv]))[0])
        slope = abs(float(b.slope(np.array([zv]))[0]))
        worst = max(worst, abs(zv - float(zref(mpmath.mpf(hv)))) * slope)
    assert worst < allowed * b.h_max
