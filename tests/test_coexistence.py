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
