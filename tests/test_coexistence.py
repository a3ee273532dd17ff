"""Coexistence (COAS) and the critical point: closed forms, asymptotics, materials, bad input."""

import math

import attrs
import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

import capelastic as ce


def nh_P(h, a):  # hand-written eq_P (tests only)
    return 1 / h + (2 * h**2 - 1 / (2 * h**4)) / a


def nh_T(h, a):  # hand-written eq_T
    return h + (1 / h**2 - h**4) / a


@attrs.define(frozen=True)
class Yeoh2(ce.Material):
    """A user law defined in the test file: W = C1 (I1-3) + C2 (I1-3)^2 with C1 = 1/2."""

    c2: float = 0.05

    def strain_energy(self, I1, I2, c2):
        return (I1 - 3) / 2 + c2 * (I1 - 3) ** 2


def test_critical_point_neo_hookean_closed_form():
    cp = ce.critical_point(ce.NeoHookean())
    assert cp.alpha_c == pytest.approx(math.sqrt(32), rel=1e-14)
    assert cp.h_c == pytest.approx(2 ** (-1 / 6), rel=1e-12)
    assert cp.pbar == pytest.approx(nh_P(cp.h_c, cp.alpha_c), rel=1e-14)
    assert cp.Tbar == pytest.approx(nh_T(cp.h_c, cp.alpha_c), rel=1e-14)


@pytest.mark.parametrize("alpha", [5.7, 6.0, 10.08, 102.0, 997.0, 1e4, 1e6])
def test_coexistence_satisfies_both_equalities(alpha):
    r = ce.SlenderModel(ce.NeoHookean(), alpha=alpha).coexistence()
    assert r.h1 < 2 ** (-1 / 6) < r.h2
    # the closed forms of the paper, evaluated independently
    assert nh_P(r.h1, alpha) == pytest.approx(nh_P(r.h2, alpha), rel=1e-13)
    assert nh_T(r.h1, alpha) == pytest.approx(nh_T(r.h2, alpha), rel=1e-13)
    assert r.pbar == pytest.approx(nh_P(r.h1, alpha), rel=1e-14)
    assert r.Tbar == pytest.approx(nh_T(r.h1, alpha), rel=1e-14)
    # Maxwell equal-area: int_{h1}^{h2} h^2 dP = 0 (independent route: quadrature of dT = -h^2 dP)
    dP = lambda h: -1 / h**2 + (4 * h + 2 / h**5) / alpha  # noqa: E731
    x, w = np.polynomial.legendre.leggauss(64)
    edges = np.geomspace(r.h1, r.h2, 9)  # the integrand is smooth: composite Gauss-Legendre
    area = sum(0.5 * (b - a) * np.sum(w * (lambda h: h**2 * dP(h))(0.5 * (a + b) + 0.5 * (b - a) * x))
               for a, b in zip(edges[:-1], edges[1:]))
    scale = r.h2**2 * abs(nh_P(r.h2, alpha)) + r.h1**2 * abs(nh_P(r.h1, alpha))
    assert abs(area) < 1e-12 * scale


def test_large_alpha_asymptotics_la_asmp_at_rate_two_thirds():
    # h1 = (2 alpha)^(-1/3) (1 + 2^(-1/3) alpha^(-2/3) + ...), h2 = alpha^(1/3) (1 - 2^(-1/3) alpha^(-2/3) + ...)
    alphas = np.geomspace(1e3, 1e7, 6)
    d1, d2 = [], []
    for a in alphas:
        r = ce.SlenderModel(ce.NeoHookean(), alpha=a).coexistence()
        d1.append(r.h1 * (2 * a) ** (1 / 3) - 1)
        d2.append(1 - r.h2 / a ** (1 / 3))
    s1 = np.polyfit(np.log(alphas), np.log(d1), 1)[0]
    s2 = np.polyfit(np.log(alphas), np.log(d2), 1)[0]
    assert s1 == pytest.approx(-2 / 3, abs=0.01)
    assert s2 == pytest.approx(-2 / 3, abs=0.01)
    assert d1[-1] * alphas[-1] ** (2 / 3) == pytest.approx(2 ** (-1 / 3), rel=1e-3)
    assert d2[-1] * alphas[-1] ** (2 / 3) == pytest.approx(2 ** (-1 / 3), rel=1e-3)


def test_near_critical_point_pair_merges_as_square_root():
    # h2 - h1 ~ (alpha - alpha_c)^(1/2) near the critical point (mean-field exponent)
    ac = math.sqrt(32)
    da = np.array([1e-6, 1e-5, 1e-4, 1e-3])
    w = [np.diff([*(lambda r: (r.h1, r.h2))(ce.SlenderModel(ce.NeoHookean(), alpha=ac + x).coexistence())])[0] for x in da]
    slope = np.polyfit(np.log(da), np.log(w), 1)[0]
    assert slope == pytest.approx(0.5, abs=0.01)


@pytest.mark.parametrize("material", [ce.Gent(Jm=20.0), ce.MooneyRivlin(ratio=0.4), Yeoh2(0.05)])
def test_coexistence_other_laws_from_the_model_and_conservation(material):
    m = ce.SlenderModel(material, alpha=50.0)
    r = m.coexistence()
    assert m.uniform_pressure(r.h1) == pytest.approx(m.uniform_pressure(r.h2), rel=1e-12)
    assert m.uniform_tension(r.h1) == pytest.approx(m.uniform_tension(r.h2), rel=1e-12)
    cp = ce.critical_point(material)
    assert m.spinodal(cp.h_c) == pytest.approx(cp.alpha_c, rel=1e-12)
    # h_c is a minimum of alpha_s
    assert m.spinodal(cp.h_c * 1.01) > cp.alpha_c and m.spinodal(cp.h_c * 0.99) > cp.alpha_c


def test_gent_critical_point_rises_above_sqrt32_as_Jm_decreases_and_tends_to_it():
    acs = [ce.critical_point(ce.Gent(Jm=J)).alpha_c for J in (5.0, 20.0, 100.0, 1e4, 1e6)]
    assert all(a > math.sqrt(32) for a in acs)
    assert np.all(np.diff(acs) < 0)
    assert acs[-1] - math.sqrt(32) < 1e-4


@given(alpha=st.floats(6.0, 1e4), Jm=st.floats(30.0, 1e4))
@settings(max_examples=12)
def test_gent_coexistence_hypothesis(alpha, Jm):
    m = ce.SlenderModel(ce.Gent(Jm=Jm), alpha=alpha)
    if alpha <= ce.critical_point(ce.Gent(Jm=Jm)).alpha_c:
        with pytest.raises(ce.NoSolutionError, match="critical point"):
            m.coexistence()
        return
    r = m.coexistence()
    assert m.uniform_pressure(r.h1) == pytest.approx(m.uniform_pressure(r.h2), rel=1e-11, abs=1e-13)
    assert m.uniform_tension(r.h1) == pytest.approx(m.uniform_tension(r.h2), rel=1e-11, abs=1e-13)


def test_gent_tends_to_neo_hookean():
    nh = ce.SlenderModel(ce.NeoHookean(), alpha=102.0).coexistence()
    errs = []
    Jms = [1e5, 1e6, 1e7]  # asymptotic once Jm >> I1 - 3 ~ 1e3 in the thread
    for J in Jms:
        g = ce.SlenderModel(ce.Gent(Jm=J), alpha=102.0).coexistence()
        errs.append(abs(g.h1 - nh.h1))
    slope = np.polyfit(np.log(Jms), np.log(errs), 1)[0]
    assert slope == pytest.approx(-1.0, abs=0.05)


@pytest.mark.parametrize("alpha", [5.0, math.sqrt(32) - 1e-9, 1.0])
def test_below_critical_point_raises_with_alpha_c(alpha):
    with pytest.raises(ce.NoSolutionError, match=r"alpha_c = 5\.6568"):
        ce.SlenderModel(ce.NeoHookean(), alpha=alpha).coexistence()


@pytest.mark.parametrize("alpha", [0.0, -3.0, float("nan"), float("inf")])
def test_bad_alpha(alpha):
    with pytest.raises(ValueError, match="alpha"):
        ce.SlenderModel(ce.NeoHookean(), alpha=alpha)


@pytest.mark.parametrize("Jm", [0.0, -1.0, float("nan"), float("inf")])
def test_bad_Jm(Jm):
    with pytest.raises(ValueError, match="Jm"):
        ce.Gent(Jm=Jm)


def test_gent_stretch_beyond_locking_raises():
    m = ce.SlenderModel(ce.Gent(Jm=10.0), alpha=50.0)
    lo, hi = m.admissible_range()
    # I1 - 3 = Jm at the locking radii (h^-4 + 2 h^2 - 3 = Jm)
    for h in (lo, hi):
        assert h**-4 + 2 * h**2 - 3 == pytest.approx(10.0, rel=1e-10)
    with pytest.raises(ce.AdmissibilityError, match="stretch limit"):
        m.check_radius(0.9 * lo)
    with pytest.raises(ce.AdmissibilityError):
        m.uniform_pressure(1.1 * hi)


def test_hdf5_round_trip_records_provenance(tmp_path):
    import h5py

    r = ce.SlenderModel(ce.Gent(Jm=30.0), alpha=60.0).coexistence()
    p = tmp_path / "co.h5"
    r.to_hdf5(p)
    back = ce.CoexistenceResult.from_hdf5(p)
    assert back.h1 == r.h1 and back.h2 == r.h2 and back.material == r.material
    with h5py.File(p) as f:
        for key in ("capelastic_version", "created", "material", "alpha", "units"):
            assert key in f.attrs
    with pytest.raises(ce.CheckpointError):
        ce.CriticalPoint.from_hdf5(p)


def test_user_material_needs_normalisation():
    @attrs.define(frozen=True)
    class Bad(ce.Material):
        def strain_energy(self, I1, I2):
            return (I1 - 3)  # shear modulus 2

    with pytest.raises(ce.MaterialError, match="shear modulus"):
        Bad()


def test_user_material_runs_through_coexistence_and_derivations_are_symbolic():
    m = ce.SlenderModel(Yeoh2(0.02), alpha=30.0)
    r = m.coexistence()
    assert r.h1 < r.h2
    # the pressure equation was derived for the user law (not hard-coded): it contains c2
    assert sp.Symbol("c2", real=True) in m.pressure_expr.free_symbols


def test_model_from_composed_energy_equals_the_shorthand():
    mat = ce.MooneyRivlin(ratio=0.3)
    a = ce.SlenderModel(ce.SurfaceEnergy() + ce.ElasticEnergy(mat), alpha=40.0).coexistence()
    b = ce.SlenderModel(mat, alpha=40.0).coexistence()
    assert (a.h1, a.h2, a.pbar, a.Tbar) == (b.h1, b.h2, b.pbar, b.Tbar)
    with pytest.raises(ValueError, match="ElasticEnergy"):
        ce.SlenderModel(ce.SurfaceEnergy() + ce.ElasticEnergy(mat) + ce.ElasticEnergy(mat), alpha=40.0)


# ----------------------------------------------------------------------------------------------------
# Independent 50-digit references (mpmath, from the formulas of docs/slender.md): w(h) = h^2 W(x) with
# x = I1 - 3 = h^-4 + 2 h^2 - 3 along the slender deformation, P = 1/h + w'/(2 h alpha) + 3/(2 alpha),
# T_u = h + (w - h w'/2)/alpha, and the pair as the root of the divided differences
# (P(h2) - P(h1))/(h2 - h1) = 0, (T_u(h2) - T_u(h1))/(h2 - h1) = 0 (no trivial root h1 = h2).
import mpmath as mp  # noqa: E402


def _mp_uniform(W, dW, alpha):
    a = mp.mpf(alpha)

    def wwp(h):
        x = h**-4 + 2 * h**2 - 3
        return h**2 * W(x), 2 * h * W(x) + h**2 * dW(x) * (4 * h - 4 / h**5)

    def P(h):
        return 1 / h + wwp(h)[1] / (2 * h * a) + 3 / (2 * a)

    def T(h):
        w, wp = wwp(h)
        return h + (w - h * wp / 2) / a

    return P, T


def mp_pair(W, dW, alpha, guess, dps=50):
    """The equal-area pair at ``dps`` digits from a guess; its residuals are checked to dps - 10 digits."""
    with mp.workdps(dps):
        P, T = _mp_uniform(W, dW, alpha)
        h1, h2 = mp.findroot(lambda a, b: [(P(b) - P(a)) / (b - a), (T(b) - T(a)) / (b - a)],
                             (mp.mpf(guess[0]), mp.mpf(guess[1])))
        assert h2 - h1 > mp.mpf(10) ** -12
        steep = 1 + abs(mp.diff(P, h1)) * h1  # next to a locking radius P is steep at the thread
        assert abs((P(h2) - P(h1)) / (h2 - h1)) < mp.mpf(10) ** -(dps - 10) * steep
        assert abs((T(h2) - T(h1)) / (h2 - h1)) < mp.mpf(10) ** -(dps - 10) * steep
        return h1, h2


def _rel(x, ref):
    return float(abs(mp.mpf(x) - ref) / ref)


# the laws of issue 8 (item 3), written without domain(): the admissible radii are found from the kernels
@attrs.define(frozen=True)
class GentLog(ce.Material):
    """Gent with sympy's log and no domain(): W = -Jm/2 log(1 - (I1 - 3)/Jm)."""

    Jm: float = 10.0

    def strain_energy(self, I1, I2, Jm):
        return -Jm / 2 * sp.log(1 - (I1 - 3) / Jm)


@attrs.define(frozen=True)
class SqrtLock(ce.Material):
    """Square-root locking, no domain(): W = Jm (1 - sqrt(1 - (I1 - 3)/Jm))."""

    Jm: float = 10.0

    def strain_energy(self, I1, I2, Jm):
        return Jm * (1 - sp.sqrt(1 - (I1 - 3) / Jm))


@attrs.define(frozen=True)
class PoleLock(ce.Material):
    """A pole at I1 - 3 = Jm, no domain(): W = x/2 + c/(Jm - x) - c/Jm - c x/Jm^2 (W'(0) = 1/2)."""

    Jm: float = 10.0
    c: float = 1.0

    def strain_energy(self, I1, I2, Jm, c):
        x = I1 - 3
        return x / 2 + c / (Jm - x) - c / Jm - c * x / Jm**2


@attrs.define(frozen=True)
class PoleLockD(PoleLock):
    """The same law with its domain() declared."""

    def domain(self, I1, I2, Jm, c):
        return Jm - (I1 - 3)


_J = mp.mpf(10)
_LAWS = {
    "gentlog": (GentLog(), lambda x: -_J / 2 * mp.log(1 - x / _J), lambda x: 1 / (2 * (1 - x / _J))),
    "sqrt": (SqrtLock(), lambda x: _J * (1 - mp.sqrt(1 - x / _J)), lambda x: 1 / (2 * mp.sqrt(1 - x / _J))),
    "pole": (PoleLock(), lambda x: x / 2 + 1 / (_J - x) - 1 / _J - x / _J**2,
             lambda x: mp.mpf(1) / 2 + 1 / (_J - x) ** 2 - 1 / _J**2),
    "poled": (PoleLockD(), lambda x: x / 2 + 1 / (_J - x) - 1 / _J - x / _J**2,
              lambda x: mp.mpf(1) / 2 + 1 / (_J - x) ** 2 - 1 / _J**2),
}


@pytest.mark.parametrize("law, alpha, guess", [
    ("gentlog", 38.0, (0.5615, 2.090)), ("gentlog", 50.0, (0.5544, 2.175)), ("gentlog", 100.0, (0.5434, 2.336)),
    ("sqrt", 20.0, (0.556, 1.983)), ("pole", 50.0, (0.5404, 2.420)), ("poled", 50.0, (0.5404, 2.420)),
    ("pole", 20.0, (0.546, 2.30)), ("poled", 100.0, (0.5377, 2.469))])
def test_laws_without_domain_reach_their_locking_radii(law, alpha, guess):
    mat, W, dW = _LAWS[law]
    m = ce.SlenderModel(mat, alpha=alpha)
    r = m.coexistence()
    ref = mp_pair(W, dW, alpha, guess)
    e = max(_rel(r.h1, ref[0]), _rel(r.h2, ref[1]))
    assert e < 1e-10
    assert e <= ce.solvers.slender.coexistence.coexistence_error_estimate(m)
    # the scan range is the open set where the kernels are finite, to round-off: the locking radii
    # I1 - 3 = Jm (h^-4 + 2 h^2 - 3 = 10), with no margin for a law without domain() (a law with one
    # keeps a relative 1e-10 inside the zero of its domain function: test_gent_edge_margin)
    lo, hi = m.scan_range()
    with mp.workdps(40):
        lock = [mp.findroot(lambda h: h**-4 + 2 * h**2 - 3 - 10, g) for g in (0.53, 2.55)]
    tol = 1e-13 if law in ("gentlog", "sqrt") else 1e-6  # the pole's rational kernel is inf within 1e-7 of it
    assert _rel(lo, lock[0]) < tol and _rel(hi, lock[1]) < tol
    assert lo > lock[0] and hi < lock[1]


@pytest.mark.parametrize("alpha", [6.0, 10.0, 28.0, 50.0, 1000.0])
def test_gent_edge_margin(alpha):
    """Gent Jm = 3516.97 (found by hypothesis): at the zero of its domain function, evaluated by
    cancellation (g = 5e-13), P is rounding noise (+6e17 at the edge, -2e16 one ulp inside) and the
    pair's brackets broke (a ZeroDivisionError, a wrong pair refused by its estimate).  The scan range
    keeps a relative 1e-10 inside the locking radii; the pair is then the one of its neighbours'
    smooth family: against Jm = 3500 and 3534 (the COAS pair depends on Jm like 1/Jm)."""
    Jm = 3516.9706820548286
    m = ce.SlenderModel(ce.Gent(Jm=Jm), alpha)
    r = m.coexistence()
    with mp.workdps(40):  # the locking radii: h^-4 + 2 h^2 - 3 = Jm
        lock = [mp.findroot(lambda h: h**-4 + 2 * h**2 - 3 - Jm, g) for g in (Jm ** -0.25, (Jm / 2) ** 0.5)]
    lo, hi = m.scan_range()
    assert 0.5e-10 < float(lo / lock[0] - 1) < 2e-10 and 0.5e-10 < float(1 - hi / lock[1]) < 2e-10
    # quadratic interpolation in 1/Jm from three neighbours (interpolation error ~ 1e-6 of their spread)
    Js = (3450.0, 3500.0, 3600.0)
    nb = [ce.SlenderModel(ce.Gent(Jm=J), alpha).coexistence() for J in Js]
    x, xs = 1 / Jm, [1 / J for J in Js]
    L = [np.prod([(x - xs[j]) / (xs[i] - xs[j]) for j in range(3) if j != i]) for i in range(3)]
    for q in ("h1", "h2", "pbar", "Tbar"):
        v = [getattr(c, q) for c in nb]
        assert abs(getattr(r, q) - sum(li * vi for li, vi in zip(L, v))) < 1e-4 * (max(v) - min(v)) + 1e-12


def test_gent_log_matches_the_library_gent():
    for alpha in (38.0, 50.0, 100.0):
        a = ce.SlenderModel(GentLog(), alpha=alpha).coexistence()
        b = ce.SlenderModel(ce.Gent(Jm=10.0), alpha=alpha).coexistence()
        assert a.h1 == pytest.approx(b.h1, rel=1e-12) and a.h2 == pytest.approx(b.h2, rel=1e-12)


# ---------------------------------------------------------------------------------- near the critical point
def _nh_mp_pair(alpha):
    """Neo-Hookean: the divided differences in closed form (no cancellation at any gap), 50 digits,
    started from the critical-point asymptotes m = h_c, d = sqrt(6 (alpha - alpha_c)/alpha_s''(h_c))."""
    with mp.workdps(50):
        a = mp.mpf(alpha)

        def f(x, y):
            s, q = x + y, x * x + y * y
            return [-1 / (x * y) + s * (2 + q / (2 * x**4 * y**4)) / a, 1 - s * (1 / (x * x * y * y) + q) / a]

        hc = mp.mpf(2) ** (-mp.mpf(1) / 6)
        d = mp.sqrt(6 * (a - mp.sqrt(32)) / (24 / hc**5 + 24 * hc))
        h1, h2 = mp.findroot(f, (hc - d, hc + d))
        assert h2 - h1 > d / 2
        assert abs(nh_P(h1, a) - nh_P(h2, a)) < mp.mpf(10) ** -45 and abs(nh_T(h1, a) - nh_T(h2, a)) < mp.mpf(10) ** -45
        return h1, h2


@pytest.mark.parametrize("d", [3e-2, 1.0001e-2, 0.9999e-2, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9])
def test_near_critical_pair_neo_hookean_to_1e_10(d):
    from capelastic.solvers.slender.coexistence import coexistence_error_estimate

    alpha = math.sqrt(32) * (1 + d)
    m = ce.SlenderModel(ce.NeoHookean(), alpha=alpha)
    r = m.coexistence()
    ref = _nh_mp_pair(alpha)
    e1, e2 = _rel(r.h1, ref[0]), _rel(r.h2, ref[1])
    est = coexistence_error_estimate(m)
    assert est == r.error_estimate and r.tolerance == 1e-10  # carried by the result
    assert max(e1, e2) < 1e-10
    assert max(e1, e2) <= est <= 1e-10  # the estimate bounds the error and meets the tolerance
    assert r.pbar == pytest.approx(float(nh_P(ref[0], mp.mpf(alpha))), rel=1e-13)
    assert r.Tbar == pytest.approx(float(nh_T(ref[0], mp.mpf(alpha))), rel=1e-13)
    # the gap itself is resolved: relative error of h2 - h1
    gap = ref[1] - ref[0]
    assert float(abs((r.h2 - r.h1) - gap) / gap) < 1e-5


@pytest.mark.parametrize("d", [1e-13, 1e-14, 1e-15])
def test_near_critical_unresolvable_pair_is_a_clear_error(d):
    alpha = math.sqrt(32) * (1 + d)
    with pytest.raises(ce.ConvergenceError, match=r"too close to the critical point alpha_c = 5\.6568.*alpha/alpha_c - 1 = "
                       r".*resolvable only to a relative") as e:
        ce.SlenderModel(ce.NeoHookean(), alpha=alpha).coexistence()
    assert e.value.diagnostics["error_estimate"] > 1e-10


def test_near_critical_looser_tolerance_and_its_honesty():
    from capelastic.solvers.slender.coexistence import coexistence_error_estimate

    for d in (1e-11, 1e-12, 1e-13):
        alpha = math.sqrt(32) * (1 + d)
        m = ce.SlenderModel(ce.NeoHookean(), alpha=alpha)
        r = m.coexistence(tol=1e-7)
        ref = _nh_mp_pair(alpha)
        assert max(_rel(r.h1, ref[0]), _rel(r.h2, ref[1])) <= coexistence_error_estimate(m, tol=1e-7) <= 1e-7
    with pytest.raises(ValueError, match="tol"):
        ce.SlenderModel(ce.NeoHookean(), alpha=10.0).coexistence(tol=0.0)


@pytest.mark.parametrize("material, W, dW", [
    (ce.Gent(Jm=10.0), lambda x: -_J / 2 * mp.log(1 - x / _J), lambda x: 1 / (2 * (1 - x / _J))),
    (Yeoh2(0.05), lambda x: x / 2 + mp.mpf("0.05") * x**2, lambda x: mp.mpf(1) / 2 + mp.mpf("0.1") * x),
    (PoleLock(), _LAWS["pole"][1], _LAWS["pole"][2])])
@pytest.mark.parametrize("d", [1e-3, 1e-6, 1e-8])
def test_near_critical_pair_other_laws(material, W, dW, d):
    from capelastic.solvers.slender.coexistence import coexistence_error_estimate

    cp = ce.critical_point(material)
    alpha = cp.alpha_c * (1 + d)
    m = ce.SlenderModel(material, alpha=alpha)
    # the pole law's kernels (a cancelled rational function) carry ~10x the rounding noise of the others:
    # at d = 1e-8 its pair is resolvable to ~1e-10 only, which the estimate says (asked for 1e-8 there)
    tol = 1e-8 if isinstance(material, PoleLock) and d < 1e-7 else 1e-10
    r = m.coexistence(tol=tol)
    ref = mp_pair(W, dW, alpha, (r.h1, r.h2))  # Newton at 50 digits on the divided differences
    e = max(_rel(r.h1, ref[0]), _rel(r.h2, ref[1]))
    assert e < 1e-10 and e <= coexistence_error_estimate(m, tol=tol) <= tol


@attrs.define(frozen=True)
class Bump(ce.Material):
    """A dip in the stiffness at I1 - 3 = x0: W = x/2 + f(x) - f(0) - f'(0) x, f = a s^2 exp(-((x - x0)/s)^2)."""

    a: float = -0.005
    x0: float = 5.0
    s: float = 1.0

    def strain_energy(self, I1, I2, a, x0, s):
        y = sp.Symbol("y")
        f = a * s**2 * sp.exp(-((y - x0) / s) ** 2)
        return (I1 - 3) / 2 + (f.subs(y, I1 - 3) - f.subs(y, 0) - sp.diff(f, y).subs(y, 0) * (I1 - 3))


def test_pressure_not_monotone_on_a_branch_is_refused_with_the_radii():
    # alpha_s dips below alpha = 10 again beyond the spinodal radius h_s1 (at h ~ 0.59): the thread branch of
    # P is not monotone, so the equal-area pair is not a coexistence of two stable cylinders
    m = ce.SlenderModel(Bump(), alpha=10.0)
    with pytest.raises(ce.NoSolutionError, match=r"P\(h\) is not monotone on the thread branch .* between the spinodal "
                       r"radius 0\.62.* and h = 0\.47.*alpha_s\(0\.5"):
        m.coexistence()
    hs1, hs2 = m.spinodal_radii()
    assert m.spinodal(hs1) == pytest.approx(10.0, rel=1e-12) and m.spinodal(hs2) == pytest.approx(10.0, rel=1e-12)
    # first crossings: alpha_s < alpha on the grid between them
    assert np.all(m.spinodal(np.linspace(hs1, hs2, 200)[1:-1]) < 10.0)


def test_spinodal_minimum_below_zero_is_a_clear_error():
    with pytest.raises(ce.NoSolutionError, match=r"unstable at every alpha"):
        ce.critical_point(Bump(a=-0.04))
