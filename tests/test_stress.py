"""Stress suite of issue 8, "never silently wrong": every public call either returns a result whose
invariants hold to its own tolerance, or raises a capelastic error (``ce.CapelasticError``) or a
ValueError with a message -- never NaN/inf in a returned number, never a raw exception
(ZeroDivisionError, IndexError, numba/scipy errors, ...), never a hang.

* hypothesis over the whole parameter space (built-in laws and three user laws defined here: a
  sqrt locking law, a Fung exponential law and a law with a pole), for the slender statics
  (coexistence, critical point, fronts, beads, periodic profiles up to the edges of their
  admissible region), selection, the slender and the full axisymmetric dispersion relations;
* fuzz of the command line (bad values, bad paths, existing outputs);
* fuzz of the file readers (truncation, flipped bytes, values edited with h5py).

Two profiles: the default run (small, derandomised: the same examples every run) and
``-m slow`` (many more, random examples).  Every check goes through :func:`check_call`.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import random
import shutil
import signal
import traceback

import attrs
import h5py
import numpy as np
import pytest
import sympy as sp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import capelastic as ce
from capelastic.cli import main

ALPHA_C = math.sqrt(32.0)
ALLOWED = (ce.CapelasticError, ValueError)
#: Seconds one call may take before it counts as a hang (small sizes everywhere: 1 s is typical).
HANG_S = 120


# =========================================================================== user laws
@attrs.define(frozen=True)
class SqrtLocking(ce.Material):
    """Locking law W = Jm (1 - sqrt(1 - (I1 - 3)/Jm)) (W ~ (I1 - 3)/2 near the reference)."""

    Jm: float = 10.0

    def strain_energy(self, I1, I2, Jm):
        return Jm * (1 - sp.sqrt(1 - (I1 - 3) / Jm))

    def domain(self, I1, I2, Jm):
        return Jm - (I1 - 3)


@attrs.define(frozen=True)
class FungStiffening(ce.Material):
    """Exponential stiffening W = (exp(b (I1 - 3)) - 1)/(2 b)."""

    b: float = 0.1

    def strain_energy(self, I1, I2, b):
        return (sp.exp(b * (I1 - 3)) - 1) / (2 * b)


@attrs.define(frozen=True)
class PoleLaw(ce.Material):
    """A law with a pole and no domain(): W = Jm (I1 - 3) / (2 (Jm - (I1 - 3))); beyond the pole W is
    finite again (negative), so only the scan of singular factors can stop the solvers there."""

    Jm: float = 10.0

    def strain_energy(self, I1, I2, Jm):
        return Jm * (I1 - 3) / (2 * (Jm - (I1 - 3)))


# =========================================================================== the one checking helper
class Hang(Exception):
    pass


@contextlib.contextmanager
def _time_limit(seconds):
    def handler(signum, frame):
        raise Hang(f"no answer after {seconds} s")

    old = signal.signal(signal.SIGALRM, handler)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


def _numbers(obj, where="result"):
    """(name, value) of every number a result carries (recursively; for profiles the documented
    scalars, which must be finite, and the wavelength/volume where they are defined)."""
    from capelastic.results.profile import Profile

    if isinstance(obj, Profile):
        names = ["pbar", "Tbar", "h_min", "h_max", "error_estimate"]
        if obj.kind != "front":
            names.append("sphericity")
        if obj.kind == "periodic":
            names += ["wavelength", "volume"]
        for n in names:
            yield f"{where}.{n}", float(getattr(obj, n))
        return
    if isinstance(obj, ce.Result):
        for n in obj.field_names():
            v = getattr(obj, n)
            if isinstance(v, (str, type(None))) or n == "tolerance":
                continue
            yield from _numbers(v, f"{where}.{n}")
        return
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield from _numbers(v, f"{where}[{k!r}]")
        return
    if isinstance(obj, (list, tuple)):
        for i, v in enumerate(obj):
            yield from _numbers(v, f"{where}[{i}]")
        return
    if isinstance(obj, (bool, str)) or obj is None:
        return
    if isinstance(obj, (int, float, complex, np.number, np.ndarray)):
        a = np.asarray(obj)
        if a.dtype.kind in "fciu":
            yield where, a
        return


def check_call(fn, repro: str = ""):
    """Run ``fn()``.  Its result must carry finite numbers only; or it raises ce.CapelasticError or
    ValueError with a non-empty message (then None is returned).  Anything else -- another
    exception, a NaN/inf, a hang -- fails the test and prints the repro."""
    try:
        with _time_limit(HANG_S):
            r = fn()
    except ALLOWED as exc:
        if not str(exc).strip():
            pytest.fail(f"{type(exc).__name__} with an empty message\nrepro: {repro}")
        return None
    except Hang:
        pytest.fail(f"hang: no answer within {HANG_S} s\nrepro: {repro}")
    except Exception as exc:  # noqa: BLE001 - the point of the test
        pytest.fail(f"raw {type(exc).__name__}: {exc}\nrepro: {repro}\n{traceback.format_exc()}")
    try:
        bad = [(n, v) for n, v in _numbers(r) if not np.all(np.isfinite(v))]
    except ALLOWED as exc:  # a documented property refused with a message is fine
        bad = [] if str(exc).strip() else [("property", exc)]
    except Exception as exc:  # noqa: BLE001
        pytest.fail(f"reading the result raised {type(exc).__name__}: {exc}\nrepro: {repro}\n{traceback.format_exc()}")
    if bad:
        pytest.fail(f"non-finite numbers in the result: {bad[:5]}\nrepro: {repro}")
    return r


def check(cond, msg, repro):
    if not cond:
        pytest.fail(f"{msg}\nrepro: {repro}")


# =========================================================================== strategies
def _logu(lo, hi):
    return st.floats(math.log10(lo), math.log10(hi)).map(lambda x: 10.0**x)


MATERIALS = st.one_of(
    st.just(ce.NeoHookean()),
    _logu(1.0, 1e6).map(lambda j: ce.Gent(Jm=j)),
    st.floats(0.0, 10.0).map(lambda r: ce.MooneyRivlin(ratio=r)),
    _logu(1.0, 1e4).map(lambda j: SqrtLocking(Jm=j)),
    _logu(1e-3, 1.0).map(lambda b: FungStiffening(b=b)),
    _logu(1.0, 1e4).map(lambda j: PoleLaw(Jm=j)),
)
#: alpha just above the law's critical point, alpha_c (1 + 10^-u), u in [2, 8] ...
NEAR_CRITICAL = st.tuples(st.just("near"), st.floats(2.0, 8.0))
#: ... or log-uniform from 6.0001 to 1e9
FAR = st.tuples(st.just("far"), st.floats(math.log10(6.0001), 9.0))
ALPHA_SPEC = st.one_of(NEAR_CRITICAL, FAR)
OH = st.one_of(st.just(0.0), st.floats(0.0, 100.0), _logu(1e-4, 100.0))
PRESTRETCH = st.one_of(st.just(1.0), st.floats(0.5, 2.0))
#: fractions of an admissible interval, crowding both edges (10^-12 ... 1 - 10^-12)
EDGE_FRACTION = st.one_of(st.floats(0.001, 0.999), _logu(1e-12, 1e-2), _logu(1e-12, 1e-2).map(lambda x: 1.0 - x))


def alpha_of(spec, material):
    kind, x = spec
    if kind == "far":
        return 10.0**x
    cp = check_call(lambda: ce.critical_point(material), f"ce.critical_point({material!r})")
    return (cp.alpha_c if cp is not None else ALPHA_C) * (1.0 + 10.0**-x)


EXAMPLES = {  # (default run, slow run)
    "coexistence": (40, 600), "front": (12, 200), "bead": (12, 200), "periodic": (12, 200), "selected": (8, 120),
    "linear": (30, 400), "axisymmetric": (4, 40), "bad_input": (10, 200),
}
PROFILES = [pytest.param(0, id="short"), pytest.param(1, id="long", marks=pytest.mark.slow)]


def run_hypothesis(name, profile, body, **strategies):
    n = EXAMPLES[name][profile]
    s = settings(max_examples=n, deadline=None, derandomize=(profile == 0), database=None, print_blob=True,
                 suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much, HealthCheck.data_too_large])
    s(given(**strategies)(body))()


def _repro(material, alpha, call, prestretch=1.0):
    ps = f", prestretch={prestretch!r}" if prestretch != 1.0 else ""
    return f"ce.SlenderModel({material!r}, alpha={alpha!r}{ps}).{call}"


# =========================================================================== invariants
def check_coexistence(m, co, repro):
    """Equal P and T_u of a nontrivial pair of stable cylinders, h1 < h_s1 < h_s2 < h2."""
    hs1, hs2 = co.spinodal
    check(0 < co.h1 < hs1 < hs2 < co.h2, f"pair and spinodal out of order: {co.h1}, {hs1}, {hs2}, {co.h2}", repro)
    tol = max(1e-10, float(getattr(co, "error_estimate", 0.0) or 0.0))
    P = check_call(lambda: m.uniform_pressure(np.array([co.h1, co.h2])), repro + " / P(h1, h2)")
    T = check_call(lambda: m.uniform_tension(np.array([co.h1, co.h2])), repro + " / T_u(h1, h2)")
    check(P is not None and T is not None, "P or T_u refused at the returned pair", repro)
    # residuals: what a relative error tol of h1 and h2 (the solver's forward-error guarantee) moves
    # P and T_u by (steep near a locking edge), plus rounding of the terms that cancel
    hh = np.array([co.h1, co.h2])
    dP = np.abs(np.asarray(m.kernels("uniform").dP(hh, m.par), dtype=float))
    eps = 2.2e-16
    sP = tol * float(np.sum(dP * hh)) + 100 * eps * (1.0 / co.h1 + abs(co.pbar))
    sT = tol * float(np.sum(dP * hh**3)) + 100 * eps * (co.h2 + abs(co.Tbar))
    check(abs(P[0] - P[1]) <= 10 * sP, f"P(h1) - P(h2) = {P[0] - P[1]:.3g} (allowed {10 * sP:.3g}, tol {tol:.1g})", repro)
    check(abs(T[0] - T[1]) <= 10 * sT, f"T_u(h1) - T_u(h2) = {T[0] - T[1]:.3g} (allowed {10 * sT:.3g})", repro)
    check(abs(co.pbar - P[0]) <= 10 * sP and abs(co.Tbar - T[0]) <= 10 * sT,
          f"pbar, Tbar = {co.pbar!r}, {co.Tbar!r} are not P(h1), T_u(h1) = {P[0]!r}, {T[0]!r}", repro)
    a = m.spinodal(np.array([co.h1, co.h2]))
    check(np.all(a >= m.alpha * (1 - 1e-9)), f"a cylinder of the pair is unstable: alpha_s = {a}, alpha = {m.alpha}",
          repro)


def check_profile(prof, repro, z=None):
    """T(z) and pbar(z), evaluated from the profile's own h, h', h'', are its constants to its
    tolerance (scaled by the size of the terms of nd_T, nd_P); h stays between h_min and h_max."""
    tol = max(prof.tolerance if math.isfinite(prof.tolerance) else 1e-10, prof.error_estimate)
    check(prof.error_estimate <= tol, f"error estimate {prof.error_estimate} above tolerance {prof.tolerance}", repro)
    hmin, hmax = prof.h_min, prof.h_max
    check(0 < hmin < hmax, f"h_min={hmin!r}, h_max={hmax!r}", repro)
    if z is None:
        if prof.kind == "periodic":
            z = np.linspace(0.0, prof.wavelength, 41)
        else:
            z = np.linspace(-30.0, 30.0, 61)
    h = check_call(lambda: prof.h(z), repro + " .h(z)")
    T = check_call(lambda: prof.T(z), repro + " .T(z)")
    p = check_call(lambda: prof.pbar_of(z), repro + " .pbar_of(z)")
    check(h is not None and T is not None and p is not None, "h(z), T(z) or pbar(z) refused inside the profile", repro)
    check(np.all(h >= hmin * (1 - 1e-12)) and np.all(h <= hmax * (1 + 1e-12)),
          f"h(z) leaves [h_min, h_max]: {h.min()!r} .. {h.max()!r} vs {hmin!r} .. {hmax!r}", repro)
    Tb, pb = prof.Tbar, float(prof.pbar)
    sT = max(1.0, abs(Tb), 2 * hmax, abs(pb) * hmax**2)
    sP = max(1.0, abs(pb), 1.0 / hmin)
    dT = float(np.max(np.abs(T - Tb)))
    dp = float(np.max(np.abs(p - pb)))
    check(dT <= 100 * tol * sT, f"T(z) - Tbar up to {dT:.3g} (allowed {100 * tol * sT:.2g}, tolerance {tol:.2g})", repro)
    check(dp <= 100 * tol * sP, f"pbar(z) - pbar up to {dp:.3g} (allowed {100 * tol * sP:.2g}, tolerance {tol:.2g})",
          repro)
    return h


def _model(material, alpha, prestretch=1.0):
    return check_call(lambda: ce.SlenderModel(material, alpha, prestretch=prestretch),
                      f"ce.SlenderModel({material!r}, alpha={alpha!r}, prestretch={prestretch!r})")


# =========================================================================== slender statics
@pytest.mark.parametrize("profile", PROFILES)
def test_coexistence_and_critical_point(profile):
    def body(material, spec):
        cp = check_call(lambda: ce.critical_point(material), f"ce.critical_point({material!r})")
        if cp is not None:
            mc = _model(material, cp.alpha_c)
            rep = f"ce.critical_point({material!r})"
            a = mc.spinodal(np.array([cp.h_c, cp.h_c * (1 - 1e-3), cp.h_c * (1 + 1e-3)]))
            check(abs(a[0] - cp.alpha_c) <= 1e-12 * cp.alpha_c, f"alpha_s(h_c) = {a[0]!r} != alpha_c {cp.alpha_c!r}", rep)
            check(np.all(a[1:] >= cp.alpha_c * (1 - 1e-13)), f"alpha_c is not a minimum of alpha_s: {a}", rep)
            check(cp.pbar == pytest.approx(float(mc.uniform_pressure(cp.h_c)), rel=1e-12)
                  and cp.Tbar == pytest.approx(float(mc.uniform_tension(cp.h_c)), rel=1e-12),
                  "pbar, Tbar of the critical point are not P(h_c), T_u(h_c)", rep)
            below = _model(material, cp.alpha_c * (1 - 1e-6))
            with pytest.raises(ce.NoSolutionError):
                below.coexistence()
        alpha = alpha_of(spec, material)
        m = _model(material, alpha)
        if m is None:
            return
        rep = _repro(material, alpha, "coexistence()")
        co = check_call(m.coexistence, rep)
        if co is not None:
            check_coexistence(m, co, rep)

    run_hypothesis("coexistence", profile, body, material=MATERIALS, spec=ALPHA_SPEC)


#: Defects this suite found, fixed in 4769461 and kept as regressions (the default run covers them):
#: * front close to the critical point: ce.SlenderModel(ce.NeoHookean(), sqrt(32) (1 + 1e-5)).coexistence_profile()
#:   raised a raw ZeroDivisionError (compiled numerics/quadrature.py assemble);
#: * bead(pbar) with pbar = pbar_COAS + (1 - 1e-10) (P(h_s1) - pbar_COAS) at alpha = 10: raw ZeroDivisionError, same place;
#: * a law with a pole and no domain() (PoleLaw(10), alpha=1e4, profile(1.1087019997177496, 0.7758421377637438)):
#:   h(z) off by 5e-6 in z with error_estimate 2e-15 (Gauss-Legendre rules not graded toward the pole).
_LOCKING_FRONT = (
    "fixed after 4485d4e by the conservation check; before: COAS fronts next to a locking radius were off in z while their "
    "error_estimate is <= 1e-10 (checked against an independent 30-digit mpmath quadrature of z = int dh/sqrt(f)): "
    "Gent(Jm=1e4), alpha=10**8.5 (h2 = 70.68 within 6e-4 of the locking radius 70.72): z off by 4.6e-6 from z ~ 21 "
    "on, T(z) - Tbar = 5.4e-6, in the cluster panels (kind 3) next to h2; n=48 or n_gauss=60 do not help. "
    "SqrtLocking(Jm=1), alpha=19109.53 (h1, h2 within 1e-8 of both edges): z off by 2e-8, pbar(z) - pbar = 5.1e-8; "
    "Gent(Jm=1), alpha=10**7.5: z off by 1e-8, pbar(z) - pbar = 3.8e-8. "
    "numerics/quadrature.py cluster panels, via solvers/slender/profiles.py coexistence_profile/build_branch")


def test_periodic_profile_of_a_law_with_a_pole():
    m = ce.SlenderModel(PoleLaw(Jm=10.0), 1e4)
    rep = "ce.SlenderModel(PoleLaw(Jm=10.0), 1e4).profile(1.1087019997177496, 0.7758421377637438)"
    prof = check_call(lambda: m.profile(1.1087019997177496, 0.7758421377637438), rep)
    check(prof is not None, "refused", rep)
    check_profile(prof, rep, np.linspace(0.0, prof.wavelength, 201))


@pytest.mark.parametrize("material,alpha", [(ce.Gent(Jm=1e4), 10**8.5), (ce.Gent(Jm=1.0), 10**7.5),
                                            (SqrtLocking(Jm=1.0), 19109.529749704405)],
                         ids=["gent-1e4", "gent-1", "sqrt-locking"])
def test_front_next_to_a_locking_radius(material, alpha):
    """Was silently wrong (%s).  Now the conservation check of the returned profile (T(z), pbar(z)
    at the plateau panels) refuses these fronts with a ConvergenceError, or they are right.""" % _LOCKING_FRONT
    m = ce.SlenderModel(material, alpha)
    rep = f"ce.SlenderModel({material!r}, {alpha!r}).coexistence_profile()"
    prof = check_call(m.coexistence_profile, rep)
    if prof is not None:
        check_profile(prof, rep, np.linspace(-40.0, 40.0, 161))


def test_bead_next_to_the_spinodal_pressure():
    for alpha, k in ((10.0, 10), (50.0, 12), (1000.0, 12), (ALPHA_C * 1.01, 8)):
        m = ce.SlenderModel(ce.NeoHookean(), alpha)
        co = m.coexistence()
        p_hi = float(m.uniform_pressure(co.spinodal[0]))
        pbar = co.pbar + (1 - 10.0**-k) * (p_hi - co.pbar)
        b = check_call(lambda: m.bead(pbar), f"ce.SlenderModel(ce.NeoHookean(), {alpha!r}).bead({pbar!r})")
        if b is not None:
            check_profile(b, f"bead({pbar!r}) at alpha={alpha!r}")


def test_front_near_the_critical_point():
    for u in (5, 6, 8):
        alpha = ALPHA_C * (1 + 10.0**-u)
        rep = f"ce.SlenderModel(ce.NeoHookean(), math.sqrt(32) * (1 + 1e-{u})).coexistence_profile()"
        f = check_call(ce.SlenderModel(ce.NeoHookean(), alpha).coexistence_profile, rep)
        if f is not None:
            check_profile(f, rep)


@pytest.mark.slow
def test_axisymmetric_growth_rate_at_huge_q_answers_in_time():
    """Found by this suite: growth_rate(1e15) took minutes (continuation from q = 0.02 with QZ at n = 120);
    since 4769461 q > 1e4 is refused; q = 1e4 itself takes ~1 min."""
    am = ce.AxisymmetricModel(ce.NeoHookean(), 50.0)
    for q in (1e15, 1e4):
        check_call(lambda: am.growth_rate(q, 1.0), f"ce.AxisymmetricModel(ce.NeoHookean(), 50.0).growth_rate({q!r}, 1.0)")


@pytest.mark.parametrize("regime", ["far", "near"])
@pytest.mark.parametrize("profile", PROFILES)
def test_coexistence_profile(profile, regime):
    def body(material, spec):
        alpha = alpha_of(spec, material)
        m = _model(material, alpha)
        if m is None:
            return
        rep = _repro(material, alpha, "coexistence_profile()")
        front = check_call(m.coexistence_profile, rep)
        if front is None:
            return
        co = m.coexistence()
        check(front.kind == "front" and front.pbar == co.pbar and front.Tbar == co.Tbar,
              "the front's constants are not the COAS pair's", rep)
        check(front.h_min == pytest.approx(co.h1, rel=1e-12) and front.h_max == pytest.approx(co.h2, rel=1e-12),
              f"front plateaus {front.h_min!r}, {front.h_max!r} vs the pair {co.h1!r}, {co.h2!r}", rep)
        z = np.linspace(-40.0, 40.0, 81)
        h = check_profile(front, rep, z)
        check(np.all(np.diff(h) >= -1e-12 * co.h2), "the front is not monotone", rep)
        hq = co.h1 + np.array([0.1, 0.5, 0.9]) * (co.h2 - co.h1)
        zq = check_call(lambda: front.z_of(hq), rep + ".z_of(h)")
        if zq is not None:
            back = front.h(zq)
            check(np.allclose(back, hq, rtol=1e-9, atol=0), f"h(z_of(h)) = {back} != {hq}", rep)

    run_hypothesis("front", profile, body, material=MATERIALS, spec=FAR if regime == "far" else NEAR_CRITICAL)


@pytest.mark.parametrize("profile", PROFILES)
def test_bead(profile):
    def body(material, spec, s):
        alpha = alpha_of(spec, material)
        m = _model(material, alpha)
        if m is None:
            return
        co = check_call(m.coexistence, _repro(material, alpha, "coexistence()"))
        if co is None:
            return
        p_hi = float(m.uniform_pressure(co.spinodal[0]))
        pbar = co.pbar + s * (p_hi - co.pbar)  # pbar_COAS < pbar < P(h_s1)
        if not co.pbar < pbar < p_hi:
            return
        rep = _repro(material, alpha, f"bead(pbar={pbar!r})")
        b = check_call(lambda: m.bead(pbar), rep)
        if b is None:
            return
        check(b.kind == "bead" and float(b.pbar) == pbar, f"bead pressure {float(b.pbar)!r} != {pbar!r}", rep)
        # the string is the thin uniform state of that pressure, with its tension
        Pth = float(m.uniform_pressure(b.h_min))
        check(abs(Pth - pbar) <= 1e-8 * (1 / b.h_min + abs(pbar)), f"P(h_string) = {Pth!r} != pbar", rep)
        check(b.Tbar == pytest.approx(float(m.uniform_tension(b.h_min)), rel=1e-8, abs=1e-12),
              f"Tbar {b.Tbar!r} != T_u(h_string)", rep)
        check(b.h_max <= co.h2 * (1 + 1e-9), f"bead radius {b.h_max!r} beyond the COAS cylinder {co.h2!r}", rep)
        h = check_profile(b, rep, np.linspace(-30.0, 30.0, 61))
        check(h[30] == pytest.approx(b.h_max, rel=1e-9), "the bead's top is not at z = 0", rep)
        check(b.sphericity > 0, f"sphericity {b.sphericity!r}", rep)

    run_hypothesis("bead", profile, body, material=MATERIALS, spec=ALPHA_SPEC, s=EDGE_FRACTION)


def _uniform_states(m, pbar):
    """The three uniform states of pressure pbar (thread, unstable, cylinder), by bisection on P."""
    hs1, hs2 = m.spinodal_radii()
    lo, hi = m.scan_range()
    P = lambda x: float(m.uniform_pressure(x)) - pbar  # noqa: E731
    out = []
    for a, b in ((lo, hs1), (hs1, hs2), (hs2, hi)):
        fa, fb = P(a), P(b)
        if fa * fb > 0:
            return None
        for _ in range(200):
            c = 0.5 * (a + b)
            fc = P(c)
            if fc == 0 or b - a <= 4e-16 * c:
                break
            a, fa, b = (c, fc, b) if fa * fc > 0 else (a, fa, c)
        out.append(0.5 * (a + b))
    return out


@pytest.mark.parametrize("profile", PROFILES)
def test_periodic_profile(profile):
    def body(material, spec, s, t):
        alpha = alpha_of(spec, material)
        m = _model(material, alpha)
        if m is None:
            return
        co = check_call(m.coexistence, _repro(material, alpha, "coexistence()"))
        if co is None:
            return
        hs1, hs2 = co.spinodal
        P1, P2 = (float(v) for v in m.uniform_pressure(np.array([hs1, hs2])))
        pbar = P2 + s * (P1 - P2)  # between the spinodal pressures
        if not P2 < pbar < P1:
            return
        cs = _uniform_states(m, pbar)
        if cs is None:
            return
        Tu = [float(v) for v in m.uniform_tension(np.array(cs))]
        T_lo, T_hi = max(Tu[0], Tu[2]), Tu[1]
        Tbar = T_lo + t * (T_hi - T_lo)  # from the plateau (long string / cylinder) to the small oscillation
        if not T_lo < Tbar < T_hi:
            return
        rep = _repro(material, alpha, f"profile(pbar={pbar!r}, Tbar={Tbar!r})")
        prof = check_call(lambda: m.profile(pbar, Tbar), rep)
        if prof is None:
            return
        check(prof.kind == "periodic" and float(prof.pbar) == pbar and prof.Tbar == Tbar, "constants changed", rep)
        check(cs[0] * (1 - 1e-12) <= prof.h_min <= cs[1] <= prof.h_max <= cs[2] * (1 + 1e-12),
              f"turning points {prof.h_min!r}, {prof.h_max!r} not around the unstable state {cs}", rep)
        L = prof.wavelength
        check(0 < L < math.inf and prof.volume > 0, f"wavelength {L!r}, volume {prof.volume!r}", rep)
        z = np.linspace(0.0, L, 41)
        h = check_profile(prof, rep, z)
        check(h[0] == pytest.approx(prof.h_min, rel=1e-9) and h[20] == pytest.approx(prof.h_max, rel=1e-9),
              f"h(0), h(L/2) = {h[0]!r}, {h[20]!r} are not h_min, h_max", rep)
        check(np.allclose(prof.h(z + L), h, rtol=1e-9, atol=0), "h(z + L) != h(z)", rep)
        check(h[0] ** 2 * L <= prof.volume <= h[20] ** 2 * L, f"volume {prof.volume!r} outside h_min^2 L, h_max^2 L", rep)

    run_hypothesis("periodic", profile, body, material=MATERIALS, spec=ALPHA_SPEC, s=EDGE_FRACTION, t=EDGE_FRACTION)


# =========================================================================== selection and dispersion
@pytest.mark.parametrize("profile", PROFILES)
def test_selected_state(profile):
    def body(material, spec, Oh, prestretch):
        alpha = alpha_of(spec, material)
        m = _model(material, alpha, prestretch)
        if m is None:
            return
        rep = _repro(material, alpha, f"selected_state(Oh={Oh!r})", prestretch)
        s = check_call(lambda: m.selected_state(Oh), rep)
        if s is None:
            return
        fm = m.fastest_mode(Oh)
        tol = s.tolerance if math.isfinite(s.tolerance) else 1e-10
        check(s.wavelength == pytest.approx(2 * math.pi / fm.q, rel=1e-12), f"wavelength {s.wavelength!r} != 2 pi/q*",
              rep)
        check(abs(s.volume_error) <= tol and abs(s.wavelength_error) <= tol and s.error_estimate <= tol,
              f"errors {s.volume_error!r}, {s.wavelength_error!r}, {s.error_estimate!r} above tolerance {tol!r}", rep)
        hb = m.base_radius
        check(s.h_min < hb < s.h_max, f"h_min={s.h_min!r}, h_b={hb!r}, h_max={s.h_max!r}", rep)
        prof = s.profile
        check(prof.wavelength == pytest.approx(s.wavelength, rel=1e-9), "the profile's period is not the state's", rep)
        check(prof.volume == pytest.approx(hb**2 * s.wavelength, rel=1e-9),
              f"volume per period {prof.volume!r} != h_b^2 lambda = {hb**2 * s.wavelength!r}", rep)
        check(float(prof.pbar) == s.pbar and prof.Tbar == s.Tbar, "the profile's constants are not the state's", rep)
        check_profile(prof, rep)

    run_hypothesis("selected", profile, body, material=MATERIALS, spec=ALPHA_SPEC, Oh=OH, prestretch=PRESTRETCH)


@pytest.mark.parametrize("profile", PROFILES)
def test_fastest_mode_and_growth_rate(profile):
    def body(material, spec, Oh, prestretch, qs):
        alpha = alpha_of(spec, material) if spec[0] == "far" else 1.0 + 10.0 * spec[1]  # stable threads too
        m = _model(material, alpha, prestretch)
        if m is None:
            return
        rep = _repro(material, alpha, f"fastest_mode(Oh={Oh!r})", prestretch)
        fm = check_call(lambda: m.fastest_mode(Oh), rep)
        q = np.asarray(qs)
        w = check_call(lambda: m.growth_rate(q, Oh), _repro(material, alpha, f"growth_rate({qs!r}, Oh={Oh!r})",
                                                           prestretch))
        if fm is None:
            if w is not None:
                check(np.all(w <= 1e-300), f"growth rates {w} > 0 where fastest_mode says stable", rep)
            return
        check(0 < fm.q < fm.q_m and fm.omega > 0, f"q*={fm.q!r}, q_m={fm.q_m!r}, omega*={fm.omega!r}", rep)
        check(fm.wavelength == pytest.approx(2 * math.pi / fm.q, rel=1e-14), "wavelength != 2 pi/q*", rep)
        near = m.growth_rate(fm.q * np.array([1 - 1e-3, 1.0, 1 + 1e-3]), Oh)
        check(near[1] == pytest.approx(fm.omega, rel=1e-12) and np.all(near <= fm.omega * (1 + 1e-12)),
              f"omega* = {fm.omega!r} is not the maximum of growth_rate near q*: {near}", rep)
        if w is not None:
            check(np.all(w <= fm.omega * (1 + 1e-12)), f"growth_rate above omega*: {w}", rep)
            inside = (q > 0) & (q < fm.q_m * (1 - 1e-9))
            # beyond q_m: decaying (viscous) or neutral (Oh = 0: oscillating, real part 0)
            stable = w[q > fm.q_m * (1 + 1e-9)]
            check(np.all(w[inside] > 0) and np.all(stable < 0 if Oh > 0 else stable <= 0),
                  f"sign of growth_rate inconsistent with the band 0 < q < q_m = {fm.q_m!r}: {w}", rep)

    qs = st.lists(st.one_of(st.floats(1e-6, 3.0), _logu(1e-8, 1e3)), min_size=1, max_size=6)
    run_hypothesis("linear", profile, body, material=MATERIALS, spec=ALPHA_SPEC, Oh=OH, prestretch=PRESTRETCH, qs=qs)


@pytest.mark.parametrize("profile", PROFILES)
def test_axisymmetric_growth_rate(profile):
    def body(material, alpha, Oh, qs):
        rep = f"ce.AxisymmetricModel({material!r}, {alpha!r}).growth_rate({qs!r}, {Oh!r})"
        am = check_call(lambda: ce.AxisymmetricModel(material, alpha), rep)
        if am is None:
            return
        w = check_call(lambda: am.growth_rate(np.asarray(qs), Oh), rep)
        if w is not None:
            # elasticity and viscosity only slow the capillary instability: below the inviscid
            # liquid's maximum growth rate 0.3433
            check(np.all(w < 0.3434), f"growth rate above the inviscid liquid's maximum: {w}", rep)

    materials = st.sampled_from([ce.NeoHookean(), ce.Gent(Jm=10.0), ce.MooneyRivlin(ratio=1.0)])
    run_hypothesis("axisymmetric", profile, body, material=materials,
                   alpha=st.one_of(st.just(math.inf), _logu(1.0, 1e4)), Oh=st.one_of(st.floats(0.05, 10.0)),
                   qs=st.lists(st.floats(0.05, 1.5), min_size=1, max_size=3))


def test_tiny_time_step_and_axisymmetric_equilibrium():
    """The expensive solvers once each, at tiny sizes: finite results, conserved volume."""
    m = ce.SlenderModel(ce.NeoHookean(), 50.0)
    rep = "ce.SlenderModel(NeoHookean(), 50).evolve(Oh=1, length=16, n=32, mode=1, t_end=3, output=None)"
    r = check_call(lambda: m.evolve(Oh=1.0, length=16.0, n=32, mode=1, t_end=3.0, output=None, progress=False), rep)
    assert r is not None
    h = np.asarray(r.h)
    check(np.all(np.isfinite(h)) and np.all(h > 0), "non-finite or negative h", rep)
    check(np.allclose(np.mean(h**2, axis=-1), 1.0, rtol=1e-9), "volume not conserved", rep)
    am = ce.AxisymmetricModel(ce.NeoHookean(), 20.0)
    rep = "ce.AxisymmetricModel(NeoHookean(), 20).periodic_state(20.0, n=8, N=48, tol=1e-4, max_refinements=1)"
    s = check_call(lambda: am.periodic_state(20.0, n=8, N=48, tol=1e-4, max_refinements=1), rep)
    if s is not None:
        check(s.r_min < 1.0 < s.r_max, f"r_min={s.r_min!r}, r_max={s.r_max!r}", rep)
        check(abs(s.volume - 20.0) <= 20.0 * max(abs(s.volume_error), 1e-12) * 10, f"volume {s.volume!r} != 20", rep)
        check(max(s.Tbar_spread, s.Kbar_spread) <= s.error_estimate * (1 + 1e-12) <= s.tolerance,
              f"spreads {s.Tbar_spread!r}, {s.Kbar_spread!r}, estimate {s.error_estimate!r}, tol {s.tolerance!r}", rep)


# =========================================================================== bad input through the API
_M50 = None


def _m50():
    global _M50
    if _M50 is None:
        _M50 = ce.SlenderModel(ce.NeoHookean(), 50.0)
    return _M50


BAD_CALLS = {
    "alpha": lambda v: ce.SlenderModel(ce.NeoHookean(), v).coexistence(),
    "Jm": lambda v: ce.SlenderModel(ce.Gent(Jm=v), 50.0).coexistence(),
    "ratio": lambda v: ce.critical_point(ce.MooneyRivlin(ratio=v)),
    "b": lambda v: ce.critical_point(FungStiffening(b=v)),
    "prestretch": lambda v: ce.SlenderModel(ce.NeoHookean(), 50.0, prestretch=v).fastest_mode(1.0),
    "prestretch-selection": lambda v: ce.SlenderModel(ce.NeoHookean(), 50.0, prestretch=v).selected_state(1.0),
    "Oh-selection": lambda v: _m50().selected_state(v),
    "Oh-fastest": lambda v: _m50().fastest_mode(v),
    "q": lambda v: _m50().growth_rate(v, 1.0),
    "bead-pbar": lambda v: _m50().bead(v),
    "profile-Tbar": lambda v: _m50().profile(1.0, v),
    "profile-pbar": lambda v: _m50().profile(v, 0.8),
    "tol": lambda v: _m50().coexistence(tol=v),
    "h": lambda v: _m50().uniform_pressure(v),
    "period": lambda v: _m50().periodic_state(v),
    "axi-alpha": lambda v: ce.AxisymmetricModel(ce.NeoHookean(), v).growth_rate(0.3, 1.0),
    "axi-q": lambda v: ce.AxisymmetricModel(ce.NeoHookean(), 50.0).growth_rate(v, 1.0),
    "axi-Oh": lambda v: ce.AxisymmetricModel(ce.NeoHookean(), 50.0).growth_rate(0.3, v),
}
BAD_VALUES = [math.nan, math.inf, -math.inf, 0.0, -0.0, -1.0, 1e308, -1e308, 5e-324, 1e-300, 1e100, -1e-100, "abc", "",
              "5", None, [1.0, 2.0], True, complex(1, 1)]
#: Found by this suite and fixed (regressions now): wrong types (None, a list, a complex) for Jm, ratio, user-law
#: parameters, pbar, Tbar, q, h raised raw TypeErrors; fastest_mode/selected_state(Oh=1e308) a raw ZeroDivisionError;
#: growth_rate(q=1e308) returned -inf (4769461, 3962b05).  Open defects of this kind: none.
BAD_DEFECTS: dict = {}


def _bad_cases():
    out = []
    for w in BAD_CALLS:
        for v in BAD_VALUES:
            reason = BAD_DEFECTS.get((w, repr(v)))
            marks = [pytest.mark.xfail(strict=True, reason=reason)] if reason else []
            out.append(pytest.param(w, v, id=f"{w}={v!r}", marks=marks))
    return out


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
@pytest.mark.parametrize("which,value", _bad_cases())
def test_bad_input_is_refused_with_a_message(which, value):
    """Every call with one bad value: a capelastic error or a ValueError with a message, or a finite
    result (for values that happen to be admissible), never a raw exception."""
    check_call(lambda: BAD_CALLS[which](value), f"{which}={value!r}")


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
@pytest.mark.parametrize("which", list(BAD_CALLS))
@pytest.mark.parametrize("profile", PROFILES)
def test_random_floats_are_refused_or_answered(profile, which):
    """Any float (hypothesis: edges, subnormals, huge, NaN, inf) for one parameter."""
    def body(v):
        check_call(lambda: BAD_CALLS[which](v), f"{which}={v!r}")

    floats = st.floats(allow_nan=True, allow_infinity=True)
    if which == "axi-q":  # 30 < q <= 1e4 is admissible and costs up to a minute (the slow test covers it)
        floats = st.one_of(st.floats(-1e300, 30.0), st.floats(1e4, 1e308, exclude_min=True),
                           st.sampled_from([math.nan, math.inf, -math.inf]))
    run_hypothesis("axisymmetric" if which.startswith("axi") else "bad_input", profile, body, v=floats)


# =========================================================================== CLI fuzz
def _cli(capsys, argv):
    """(exit code, stdout, stderr) of one CLI call; argparse's SystemExit counts as its code."""
    try:
        with _time_limit(HANG_S):
            rc = main(argv)
    except SystemExit as exc:
        rc = exc.code
    except Exception as exc:  # noqa: BLE001
        out, err = capsys.readouterr()
        pytest.fail(f"capelastic {' '.join(argv)} raised {type(exc).__name__}: {exc}\n{traceback.format_exc()}")
    out, err = capsys.readouterr()
    return rc, out, err


def check_cli_error(capsys, argv, codes=(2,)):
    rc, out, err = _cli(capsys, argv)
    rep = "capelastic " + " ".join(argv)
    check(rc in codes, f"exit code {rc!r}, expected {codes}; stderr: {err[-500:]}", rep)
    check("Traceback" not in err, f"a traceback on stderr:\n{err[-2000:]}", rep)
    if "--json" in argv:
        lines = out.splitlines()
        check(len(lines) == 1, f"--json must print exactly one JSON object, got {out!r}", rep)
        d = json.loads(lines[0])
        if rc == 2:
            check("error" in d and d.get("message"), f"JSON without error/message: {d}", rep)
    else:
        check(err.strip(), "no message on stderr", rep)
    return rc, out, err


# values refused by the library's own checks (the argparse cases are separate below)
CLI_BAD_VALUES = [
    ["coexistence", "--alpha", "nan"], ["coexistence", "--alpha", "inf"], ["coexistence", "--alpha", "-1"],
    ["coexistence", "--alpha", "0"], ["coexistence", "--alpha", "3"], ["coexistence", "--alpha", "1e308"],
    ["coexistence", "--alpha", "50", "--material", "gent", "--Jm", "nan"],
    ["coexistence", "--alpha", "50", "--material", "gent", "--Jm", "-5"],
    ["coexistence", "--alpha", "50", "--material", "gent", "--Jm", "1e300"],
    ["coexistence", "--alpha", "50", "--material", "mooney-rivlin", "--ratio", "-1"],
    ["coexistence", "--alpha", "50", "--material", "nosuch"], ["coexistence", "--alpha", "50", "--material", "os:path"],
    ["coexistence", "--alpha", "50", "--material", "nosuchmodule_xyz:X"],
    ["coexistence", "--alpha", "50", "--material", "capelastic:NoSuchClass"],
    ["coexistence", "--alpha", "50", "--param", "Jm=3"], ["coexistence", "--alpha", "50", "--Jm", "3"],
    ["coexistence", "--alpha", "50", "--material", "gent", "--param", "Jm=abc"],
    ["coexistence", "--alpha", "50", "--material", "gent", "--param", "=3"],
    ["coexistence", "--alpha", "50", "--material", "gent", "--param", "Jm=1,2"],
    ["coexistence", "--alpha", "50", "--material", "gent", "--Jm", "3", "--param", "Jm=4"],
    ["critical-point", "--material", "gent", "--Jm", "-1"],
    ["fastest-mode", "--alpha", "3"], ["fastest-mode", "--alpha", "10", "--Oh", "-1"],
    ["fastest-mode", "--alpha", "10", "--Oh", "nan"], ["fastest-mode", "--alpha", "10", "--Oh", "inf"],
    ["fastest-mode", "--alpha", "10", "--prestretch", "0"], ["fastest-mode", "--alpha", "10", "--prestretch", "-2"],
    ["fastest-mode", "--alpha", "10", "--prestretch", "1e300"],
    ["dispersion", "--alpha", "10", "--Oh", "1", "--q", "-1"], ["dispersion", "--alpha", "10", "--Oh", "1", "--q", "nan"],
    ["dispersion", "--alpha", "10", "--Oh", "1", "-n", "2"], ["dispersion", "--alpha", "-10", "--Oh", "1"],
    ["dispersion", "--alpha", "10", "--Oh", "-1", "--model", "slender"],
    ["profile", "--alpha", "50", "--bead", "nan"], ["profile", "--alpha", "50", "--bead", "-1"],
    ["profile", "--alpha", "50", "--bead", "1e300"], ["profile", "--alpha", "50", "--pbar", "1.0"],
    ["profile", "--alpha", "50", "--pbar", "1", "--Tbar", "nan"], ["profile", "--alpha", "50", "--pbar", "1e300",
                                                                      "--Tbar", "1"],
    ["profile", "--alpha", "3"], ["equilibrium", "--alpha", "50", "--period", "-1"],
    ["equilibrium", "--alpha", "50", "--period", "nan"], ["equilibrium", "--alpha", "50", "--Oh", "-1"],
    ["equilibrium", "--alpha", "3", "--Oh", "1"],
    ["sweep", "coexistence", "--alpha", "10", "-j", "0"], ["sweep", "coexistence", "--alpha", "10", "--param", "Jm=abc"],
    ["phase-map", "--n-alpha", "0"], ["phase-map", "--alpha-range", "100", "10"], ["phase-map", "--Oh", "-1"],
    ["evolve", "--alpha", "50", "--Oh", "1", "--n", "-3"], ["evolve", "--alpha", "50", "--Oh", "1", "--length", "nan"],
    ["evolve", "--alpha", "50", "--Oh", "1", "--length", "-1"], ["evolve", "--alpha", "50", "--Oh", "-1"],
    ["evolve", "--alpha", "50", "--Oh", "1", "--restart", "/nonexistent/run.h5"],
    ["evolve", "--alpha", "50", "--Oh", "1", "--rtol", "-1"], ["evolve", "--alpha", "50", "--Oh", "1", "--amplitude",
                                                               "nan"],
]


def _with_outputs(argv, tmp_path):
    """Outputs into tmp_path for the commands that write files by default."""
    cmd = argv[0] if argv[0] != "sweep" else "sweep"
    extra = []
    if cmd in ("profile", "equilibrium", "evolve") and "-o" not in argv:
        extra = ["-o", str(tmp_path / f"{cmd}.h5")]
    if cmd == "phase-map":
        extra = ["-o", str(tmp_path / "pm.h5"), "--plot", str(tmp_path / "pm.png")]
    return argv + extra


@pytest.mark.parametrize("json_flag", [False, True], ids=["text", "json"])
@pytest.mark.parametrize("argv", CLI_BAD_VALUES, ids=[" ".join(a) for a in CLI_BAD_VALUES])
def test_cli_bad_values(capsys, tmp_path, argv, json_flag):
    argv = _with_outputs(list(argv), tmp_path) + (["--json"] if json_flag else [])
    check_cli_error(capsys, argv)
    assert not any(p.suffix in (".h5", ".png") for p in tmp_path.iterdir())  # nothing written on an error


CLI_PARSER_ERRORS = [
    ["coexistence", "--alpha", "abc"], ["coexistence", "--alpha", ""], ["coexistence"],
    ["fastest-mode", "--alpha", "10", "--Oh", "1,0"], ["dispersion", "--alpha", "10", "--Oh", "1", "-n", "2.5"],
    ["cache", "bogus"], ["sweep", "nosuchstudy", "--alpha", "10"],
]


@pytest.mark.parametrize("argv", CLI_PARSER_ERRORS, ids=[" ".join(a) for a in CLI_PARSER_ERRORS])
def test_cli_parser_errors_text(capsys, argv):
    check_cli_error(capsys, list(argv))


@pytest.mark.parametrize("argv", CLI_PARSER_ERRORS, ids=[" ".join(a) for a in CLI_PARSER_ERRORS])
def test_cli_parser_errors_json(capsys, argv):
    """Found by this suite (fixed in 4769461): argparse errors printed nothing on stdout with --json."""
    check_cli_error(capsys, list(argv) + ["--json"])


def test_cli_huge_wavenumber(capsys):
    """Found by this suite (fixed in 4769461): 'cannot convert float NaN to integer' (stability.default_n)."""
    rc, out, err = check_cli_error(capsys, ["dispersion", "--alpha", "10", "--Oh", "1", "--q", "1e300", "--json"])
    d = json.loads(out)
    check("q" in d["message"] and "NaN" not in d["message"], f"message does not name q: {d['message']!r}", "q=1e300")


def test_cli_huge_grid(capsys):
    """Found by this suite (fixed in 4769461): a raw MemoryError (a 2e6 x 2e6 matrix) out of cli.main."""
    check_cli_error(capsys, ["dispersion", "--alpha", "10", "--Oh", "1", "--q", "0.3", "-n", "1000000", "--json"])


def test_cli_bad_paths(capsys, tmp_path):
    cases = [
        ["coexistence", "--alpha", "20", "-o", str(tmp_path / "missing" / "co.h5")],
        ["profile", "--alpha", "20", "-o", str(tmp_path / "missing" / "p.h5")],
        ["profile", "--alpha", "20", "-o", str(tmp_path / "p.h5"), "--plot", str(tmp_path / "missing" / "p.png")],
        ["coexistence", "--alpha", "20", "-o", str(tmp_path)],  # a directory as output
        ["critical-point", "-o", str(tmp_path)],
        ["coexistence", "--alpha", "20", "-o", str(tmp_path / "file.txt" / "co.h5")],  # a file as directory
    ]
    (tmp_path / "file.txt").write_text("x")
    for argv in cases:
        for js in ([], ["--json"]):
            check_cli_error(capsys, argv + js)
    # a directory as output even with --overwrite: refused, the directory survives
    for js in ([], ["--json"]):
        check_cli_error(capsys, ["coexistence", "--alpha", "20", "-o", str(tmp_path), "--overwrite"] + js)
    assert tmp_path.is_dir()


@pytest.mark.skipif(hasattr(os, "geteuid") and os.geteuid() == 0, reason="root writes into read-only directories")
def test_cli_read_only_directory(capsys, tmp_path):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    try:
        for js in ([], ["--json"]):
            check_cli_error(capsys, ["coexistence", "--alpha", "20", "-o", str(ro / "co.h5")] + js)
        assert not list(ro.iterdir())
    finally:
        ro.chmod(0o700)


def test_cli_existing_outputs_are_not_replaced(capsys, tmp_path):
    co, pr, png = tmp_path / "co.h5", tmp_path / "p.h5", tmp_path / "p.png"
    for p in (co, pr, png):
        p.write_bytes(b"precious")
    for argv in (["coexistence", "--alpha", "20", "-o", str(co)], ["critical-point", "-o", str(co)],
                 ["profile", "--alpha", "20", "-o", str(pr)],
                 ["profile", "--alpha", "20", "-o", str(tmp_path / "new.h5"), "--plot", str(png)],
                 ["equilibrium", "--alpha", "20", "--Oh", "1", "-o", str(pr)]):
        for js in ([], ["--json"]):
            _, out, _ = check_cli_error(capsys, argv + js)
            if js:
                check(json.loads(out)["error"] == "FileExistsError", out, argv)
    assert all(p.read_bytes() == b"precious" for p in (co, pr, png))
    assert not (tmp_path / "new.h5").exists()


def test_cli_sweep_failures_exit_1(capsys):
    for argv in (["sweep", "coexistence", "--alpha", "2", "3"], ["sweep", "coexistence", "--alpha", "nan", "-1"]):
        check_cli_error(capsys, argv + ["--json"], codes=(1,))
        rc, out, err = _cli(capsys, argv)
        check(rc == 1 and "Traceback" not in err, f"exit {rc}", argv)


def test_cli_random_argument_fuzz(capsys, tmp_path):
    """Seeded random argument vectors (values of every kind for every option of a command)."""
    rng = random.Random(8)
    values = ["nan", "inf", "-inf", "-1", "0", "1e-300", "1e308", "abc", "", "1,2", "0x10", "10", "0.5", "1e9"]
    commands = {
        "coexistence": ["--alpha", "--Jm", "--ratio"], "critical-point": ["--Jm", "--ratio"],
        "fastest-mode": ["--alpha", "--Oh", "--prestretch"], "dispersion": ["--alpha", "--Oh", "--q"],
        "profile": ["--alpha", "--bead", "--pbar", "--Tbar"],
    }
    for _ in range(60):
        cmd = rng.choice(sorted(commands))
        argv = [cmd]
        for opt in commands[cmd]:
            if opt == "--alpha" or rng.random() < 0.5:
                argv += [opt, rng.choice(values)]
        if "--Jm" in argv:
            argv += ["--material", "gent"]
        elif "--ratio" in argv:
            argv += ["--material", "mooney-rivlin"]
        if cmd == "profile":
            argv += ["-o", str(tmp_path / f"p{_}.h5")]
        rc, out, err = _cli(capsys, argv)
        rep = "capelastic " + " ".join(argv)
        check(rc in (0, 2), f"exit code {rc!r}", rep)
        check("Traceback" not in err, f"traceback:\n{err[-1500:]}", rep)
        if rc == 2:
            check(err.strip(), "exit 2 without a message", rep)


# =========================================================================== file-reader fuzz
@pytest.fixture(scope="module")
def result_files(tmp_path_factory):
    d = tmp_path_factory.mktemp("results")
    m = ce.SlenderModel(ce.NeoHookean(), 20.0)
    objs = {"coexistence": m.coexistence(), "front": m.coexistence_profile(), "selected": m.selected_state(1.0)}
    paths = {}
    for k, r in objs.items():
        paths[k] = d / f"{k}.h5"
        r.to_hdf5(paths[k])
    return objs, paths


_Z = np.linspace(-25.0, 25.0, 51)


def _values(r):
    """Everything a reader returns, for comparison with the original."""
    from capelastic.results.profile import Profile

    if isinstance(r, Profile):
        per = r.kind == "periodic"
        d = {"kind": r.kind, "pbar": float(r.pbar), "Tbar": r.Tbar, "h": r.h(_Z).tolist(), "T": r.T(_Z).tolist(),
             "est": r.error_estimate, "params": r.parameters, "material": r.material.to_dict(),
             "volume": r.volume if per else None, "L": r.wavelength if per else None, "h_min": r.h_min, "h_max": r.h_max}
        d["tolerance"] = r.tolerance  # NaN when none was asked for (the data then may or may not hold the key)
        for k, v in r.data.items():
            if k == "tolerance":
                continue
            d["data." + k] = np.asarray(v, dtype=object).tolist() if isinstance(v, (tuple, list)) else \
                (v.tolist() if isinstance(v, np.ndarray) else v)
        return d
    d = {"type": type(r).__name__, "params": r.parameters, "material": r.material.to_dict() if r.material else None}
    for n in r.field_names():
        v = getattr(r, n)
        d[n] = _values(v) if isinstance(v, ce.Result) else v
    return d


def _same(a, b):
    return json.dumps(a, sort_keys=True, default=repr) == json.dumps(b, sort_keys=True, default=repr)


def read_checked(path, original, repro):
    """ce.read_result: a CheckpointError, or an object equal to the original -- nothing else."""
    try:
        with _time_limit(HANG_S):
            r = ce.read_result(path)
    except ce.CheckpointError as exc:
        check(str(exc).strip(), "CheckpointError without a message", repro)
        return "refused"
    except Exception as exc:  # noqa: BLE001
        pytest.fail(f"read_result raised {type(exc).__name__}: {exc}\nrepro: {repro}\n{traceback.format_exc()}")
    try:
        same = _same(_values(r), _values(original))
    except Exception as exc:  # noqa: BLE001
        pytest.fail(f"the object read back fails to evaluate ({type(exc).__name__}: {exc})\nrepro: {repro}")
    check(same, "read_result returned a silently different object", repro)
    return "equal"


@pytest.mark.parametrize("kind", ["coexistence", "front", "selected"])
def test_round_trip_and_truncated_files(result_files, tmp_path, kind):
    objs, paths = result_files
    assert read_checked(paths[kind], objs[kind], "intact file") == "equal"
    raw = paths[kind].read_bytes()
    n = len(raw)
    for k in sorted({0, 1, 7, 8, 64, 512, 1024, 2048, 4096, n // 4, n // 2, 3 * n // 4, n - 4096, n - 512, n - 8, n - 1}):
        p = tmp_path / f"t{k}.h5"
        p.write_bytes(raw[:k])
        check(read_checked(p, objs[kind], f"{kind} file truncated to {k} of {n} bytes") == "refused",
              "a truncated file was read", k)


def _flip_child(original: str, workdir: str, n_flips: int, seed: int, unsealed: bool = False) -> None:
    """Child process of the flip fuzz (a crash of HDF5 must not take pytest down): flips one bit of
    ``original`` per trial, reads it with ce.read_result and prints one line per trial before reading
    ("trial pos bit") and one JSON summary at the end; the reference is the intact file read back.
    ``unsealed``: the seal is removed (an older version's file) and only the HDF5 body is flipped, so
    the probe process and the in-file checks (digest, fletcher32, physics) are what refuse it."""
    import pathlib

    from capelastic.results._hdf5 import USERBLOCK

    ref = _values(ce.read_result(original))
    raw = bytearray(pathlib.Path(original).read_bytes())
    lo = 0
    if unsealed:
        raw[:USERBLOCK] = bytes(USERBLOCK)
        lo = USERBLOCK
    rng = random.Random(seed)
    bad = []
    for i in range(n_flips):
        pos, bit = rng.randrange(lo, len(raw)), 1 << rng.randrange(8)
        b = bytearray(raw)
        b[pos] ^= bit
        p = pathlib.Path(workdir) / "flip.h5"
        p.write_bytes(bytes(b))
        print(f"trial {i} byte {pos} xor {bit:#04x}", flush=True)
        try:
            r = ce.read_result(p)
        except ce.CheckpointError as exc:
            if not str(exc).strip():
                bad.append((pos, bit, "CheckpointError without a message"))
            continue
        except Exception as exc:  # noqa: BLE001
            bad.append((pos, bit, f"raw {type(exc).__name__}: {exc}"))
            continue
        try:
            if not _same(_values(r), ref):
                bad.append((pos, bit, "read back a silently different object"))
        except Exception as exc:  # noqa: BLE001
            bad.append((pos, bit, f"the object read back fails to evaluate: {type(exc).__name__}: {exc}"))
    print(json.dumps({"bad": bad}), flush=True)


def _flip_fuzz(result_files, tmp_path, kind, n_flips, seed, unsealed=False):
    import subprocess
    import sys
    import textwrap

    objs, paths = result_files
    code = textwrap.dedent(f"""
        import sys
        sys.path.insert(0, {os.path.dirname(__file__)!r})
        import test_stress
        test_stress._flip_child({str(paths[kind])!r}, {str(tmp_path)!r}, {n_flips}, {seed}, {unsealed!r})
    """)
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=30 * HANG_S)
    lines = proc.stdout.strip().splitlines()
    last = lines[-1] if lines else ""
    check(proc.returncode == 0, f"the reader crashed the process (exit {proc.returncode}) on {kind} file, {last}; "
          f"stderr: {proc.stderr[-1500:]}", f"flip fuzz of the {kind} file, seed {seed}")
    bad = json.loads(last)["bad"]
    check(not bad, f"{len(bad)} of {n_flips} flipped files: {bad[:5]}", f"flip fuzz of the {kind} file, seed {seed}")


#: Found by this suite (fixed in 4769461): one flipped byte made read_result raise raw OSError / RuntimeError /
#: TypeError (results/_hdf5.py open_result and verify_digest outside their try, content_digest sorting str and
#: bytes names, Result._read missing RuntimeError).
@pytest.mark.parametrize("kind", ["coexistence", "front", "selected"])
def test_flipped_bytes(result_files, tmp_path, kind):
    _flip_fuzz(result_files, tmp_path, kind, 200, seed=1)


@pytest.mark.parametrize("kind", ["coexistence", "front", "selected"])
def test_flipped_bytes_of_an_unsealed_file(result_files, tmp_path, kind):
    """Files without a seal (written before it): each read costs a probe process, so fewer flips."""
    _flip_fuzz(result_files, tmp_path, kind, 15, seed=3, unsealed=True)


@pytest.mark.slow
@pytest.mark.parametrize("kind", ["coexistence", "front", "selected"])
def test_flipped_bytes_of_an_unsealed_file_long(result_files, tmp_path, kind):
    _flip_fuzz(result_files, tmp_path, kind, 400, seed=4, unsealed=True)


#: Found by this suite (fixed since): one flipped bit in the size field of a string attribute message killed the
#: interpreter with SIGSEGV inside h5py attrs.__getitem__ (HDF5 2.0.0 / h5py 3.16.0), before any check of ours could
#: refuse the file: ce.SlenderModel(ce.NeoHookean(), 20.0).coexistence().to_hdf5(p); flip bit 0x02 of the byte 17
#: after the first 'material' (the attribute name); ce.read_result(p) -> exit -11.  Now every file carries a seal (the
#: SHA-256 of its bytes in the HDF5 user block) checked before h5py parses it, and a file that cannot be proved intact
#: by its seal (no seal: files of older versions, runs killed before their next seal) is first read by a probe process.
@pytest.mark.slow
@pytest.mark.parametrize("kind", ["coexistence", "front", "selected"])
def test_flipped_bytes_long(result_files, tmp_path, kind):
    _flip_fuzz(result_files, tmp_path, kind, 3000, seed=2)


@pytest.mark.parametrize("sealed", [True, False], ids=["sealed", "seal-removed"])
def test_flipped_attribute_size_does_not_crash(tmp_path, sealed):
    import subprocess
    import sys
    import textwrap

    code = textwrap.dedent(f"""
        import capelastic as ce
        p = {str(tmp_path / "co.h5")!r}
        ce.SlenderModel(ce.NeoHookean(), 20.0).coexistence().to_hdf5(p)
        b = bytearray(open(p, "rb").read())
        i = b.find(b"material")
        assert i > 0
        b[i + 17] ^= 0x02
        if not {sealed!r}:
            b[:512] = bytes(512)  # an unsealed file (an older version's, or a run killed before its seal)
        open(p, "wb").write(bytes(b))
        try:
            ce.read_result(p)
            print("read")
        except ce.CheckpointError as exc:
            print("refused:", exc)
    """)
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=HANG_S)
    out = proc.stdout.strip()
    want = "SHA-256 digest" if sealed else "crashes the HDF5 library"
    check(proc.returncode == 0 and out.startswith("refused:") and want in out,
          f"exit {proc.returncode}, stdout {proc.stdout!r}, stderr {proc.stderr[-800:]!r}", "flipped attribute size")


def _flip_at(path, needle: bytes, offset: int, bit: int):
    raw = bytearray(path.read_bytes())
    i = raw.find(needle)
    assert i >= 0, needle
    raw[i + offset] ^= bit
    path.write_bytes(bytes(raw))


def test_flipped_global_heap_signature(result_files, tmp_path):
    objs, paths = result_files
    p = tmp_path / "gcol.h5"
    shutil.copy(paths["coexistence"], p)
    _flip_at(p, b"GCOL", 0, 0x01)
    read_checked(p, objs["coexistence"], "coexistence file with the GCOL signature flipped")


def test_flipped_attribute_name(result_files, tmp_path):
    objs, paths = result_files
    p = tmp_path / "name.h5"
    shutil.copy(paths["coexistence"], p)
    _flip_at(p, b"spinodal", 0, 0x80)
    read_checked(p, objs["coexistence"], "coexistence file with the name 'spinodal' made non-UTF-8")


def _set(name, value, grp=None):
    def edit(f):
        (f if grp is None else f[grp]).attrs[name] = value
    return edit


def _scale(name, factor, grp):
    def edit(f):
        g = f[grp]
        g.attrs[name] = g.attrs[name] * factor
    return edit


def _del(name, grp=None):
    def edit(f):
        g = f if grp is None else f[grp]
        if name in g.attrs:
            del g.attrs[name]
        else:
            del g[name]
    return edit


def _replace(name, fn, grp):
    def edit(f):
        a = fn(np.array(f[grp][name]))
        del f[grp][name]
        f[grp].create_dataset(name, data=a)
    return edit


_PANELS = {"front": "panels", "selected": "fields/profile/panels"}
#: edits of every kind of file (as an attacker with h5py would: with the digest left or recomputed)
EDITS_ALL = {
    "alpha edited": _set("alpha", 20.5),
    "kind unknown": _set("kind", "nonsense"),
    "format foreign": _set("format", "hdf5-of-someone-else"),
    "material unknown": _set("material_parameters", json.dumps({"class": "nosuch.module:Law"})),
    "material parameters not JSON": _set("material_parameters", "{not json"),
    "material parameters a list": _set("material_parameters", "[1, 2]"),
    "material with a foreign parameter": _set("material_parameters", json.dumps({"Jm": -1.0})),
    "parameters not JSON": _set("parameters", "{x"),
    "digest removed": _del("content_sha256"),
    "digest an integer": _set("content_sha256", 12345),
    "digest empty": _set("content_sha256", ""),
    "extra attribute": _set("zzz", 1.0),
}
EDITS_FIELDS = {  # coexistence and selected state
    "fields removed": _del("fields"),
    "Tbar removed": _del("Tbar", "fields"),
    "Tbar NaN": _set("Tbar", math.nan, "fields"),
    "Tbar inf": _set("Tbar", math.inf, "fields"),
    "Tbar a string": _set("Tbar", "abc", "fields"),
    "Tbar an array": _set("Tbar", np.arange(3.0), "fields"),
}
EDITS_PROFILE = {
    "panel series removed": _del("cz"),
    "panel series NaN": _replace("cz", lambda a: a * np.nan, None),
    "panel series of strings": _replace("cz", lambda a: np.array([b"x"] * 3), None),
    "panel kinds fractional": _replace("kinds", lambda a: a.astype(float) + 0.5, None),
    "panel count huge": _set("n", 10**12),
    "pbar shifted 1e-4": _scale("pbar", 1 + 1e-4, None),
    "Tbar shifted 1e-4": _scale("Tbar", 1 + 1e-4, None),
    "z_lo NaN": _set("z_lo", math.nan),
}
#: Found by this suite (fixed in 4769461): crafted files (digest recomputed) with Tbar removed, NaN, inf, a string or an
#: array read back as Tbar=nan/inf/'abc'/array, or (removed) raised a raw TypeError from Result._read.
def _edit_cases():
    out = []
    for kind in ("coexistence", "front", "selected"):
        edits = dict(EDITS_ALL)
        if kind != "front":
            edits.update(EDITS_FIELDS)
        if kind != "coexistence":
            edits.update({k: v for k, v in EDITS_PROFILE.items()})
        for name in edits:
            for redigest in (False, True):
                if name.startswith("digest") and redigest:
                    continue
                if name in ("alpha edited", "extra attribute") and redigest:
                    continue  # root copies not read back: equal to the original (checked without redigest)
                out.append(pytest.param(kind, name, redigest, id=f"{kind}-{name}-{'crafted' if redigest else 'edited'}"))
    return out


@pytest.mark.parametrize("kind,name,redigest", _edit_cases())
def test_edited_values(result_files, tmp_path, kind, name, redigest):
    from capelastic.results._hdf5 import DIGEST_ATTR, content_digest, seal

    objs, paths = result_files
    edits = {**EDITS_ALL, **EDITS_FIELDS, **EDITS_PROFILE}
    p = tmp_path / "e.h5"
    shutil.copy(paths[kind], p)
    with h5py.File(p, "r+") as f:
        grp = _PANELS.get(kind) if name in EDITS_PROFILE else None
        if grp is not None:  # profile edits address the panels group
            edits[name](_Scoped(f[grp]))
        else:
            edits[name](f)
        if redigest:
            f.attrs[DIGEST_ATTR] = content_digest(f)
    if redigest:
        seal(p)  # ... and the seal of the file's bytes
    else:  # the seal would refuse every edit unread: without it, the in-file checks must (older files)
        raw = bytearray(p.read_bytes())
        raw[:512] = bytes(512)
        p.write_bytes(bytes(raw))
    outcome = read_checked(p, objs[kind], f"{kind} file, {name}, digest {'recomputed' if redigest else 'left'}")
    if not redigest:
        check(outcome == "refused" or name in ("extra attribute",), "an edited file was read", name)


class _Scoped:
    """A panels group seen as the root of the edit functions (f[None] and f.attrs address it)."""

    def __init__(self, g):
        self._g = g
        self.attrs = g.attrs

    def __getitem__(self, k):
        return self._g if k is None else self._g[k]

    def __contains__(self, k):
        return k in self._g

    def __delitem__(self, k):
        del self._g[k]


def test_crafted_profile_volume_is_refused(tmp_path):
    """Found by this suite (fixed in 4769461): V_total * 1.01 with the digest recomputed read back a 1% wrong volume."""
    from capelastic.results._hdf5 import DIGEST_ATTR, content_digest, seal

    prof = ce.SlenderModel(ce.NeoHookean(), 20.0).selected_state(1.0).profile
    p = tmp_path / "per.h5"
    prof.to_hdf5(p)
    with h5py.File(p, "r+") as f:
        f["panels"].attrs["V_total"] = f["panels"].attrs["V_total"] * 1.01
        f.attrs[DIGEST_ATTR] = content_digest(f)
    seal(p)
    read_checked(p, prof, "periodic profile with V_total * 1.01, digest recomputed")


def test_crafted_profile_small_tension_shift_is_refused(result_files, tmp_path):
    """Found by this suite (fixed in 4769461): Tbar * (1 + 1e-6) was accepted (allowed 1e-6 * scale)."""
    from capelastic.results._hdf5 import DIGEST_ATTR, content_digest, seal

    objs, paths = result_files
    p = tmp_path / "t.h5"
    shutil.copy(paths["front"], p)
    with h5py.File(p, "r+") as f:
        f["panels"].attrs["Tbar"] = f["panels"].attrs["Tbar"] * (1 + 1e-6)
        f.attrs[DIGEST_ATTR] = content_digest(f)
    seal(p)
    read_checked(p, objs["front"], "front with Tbar * (1 + 1e-6), digest recomputed")


def test_profile_round_trip_keeps_its_tolerance(result_files):
    """Found by this suite (fixed in 4769461): the tolerance read back as NaN."""
    objs, paths = result_files
    assert ce.read_result(paths["front"]).tolerance == objs["front"].tolerance
