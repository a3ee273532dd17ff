"""Independent checks of the materials, their stresses and the slender derivations.

Every expected value is computed here by another route than the package's: closed forms of the
paper written by hand, simple shear for the shear modulus, sympy differentiation of W(F) for the
first Piola-Kirchhoff stress, mpmath for Gent's energy near the reference state, the exact flat-region
conservation laws (section "Neo-Hookean solid: recovering the slender results") for the uniform
pressure and tension of every law, finite differences for the Maxwell relation.
"""

import itertools
import math

import attrs
import mpmath
import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

import capelastic as ce
from capelastic import codegen
from capelastic.materials import I1, I2, axisymmetric_gradient, material_from_dict, stresses
from capelastic.models.slender import alpha_s_, h, hp, hpp, pbar_


# --------------------------------------------------------------------------- user laws (test-only)
@attrs.define(frozen=True)
class UserYeoh(ce.Material):
    """Yeoh law normalised to mu0 = 1: W = (I1-3)/2 + c2 (I1-3)^2 + c3 (I1-3)^3."""

    c2: float = 0.1
    c3: float = 0.01

    def strain_energy(self, I1, I2, c2, c3):
        x = I1 - 3
        return x / 2 + c2 * x**2 + c3 * x**3


@attrs.define(frozen=True)
class UserFung(ce.Material):
    """Fung-type exponential law, mu0 = 1."""

    b: float = 0.5

    def strain_energy(self, I1, I2, b):
        return (sp.exp(b * (I1 - 3)) - 1) / (2 * b)


def _laws():
    return [ce.NeoHookean(), ce.Gent(10.0), ce.Gent(2.0), ce.MooneyRivlin(0.5), ce.MooneyRivlin(3.0), UserYeoh(),
            UserFung()]


LAW_IDS = ["neo-hookean", "gent10", "gent2", "mr0.5", "mr3", "yeoh", "fung"]


def _W_numeric(m, i1, i2):
    # invariants first, parameter values last (no float cancellation in W's coefficients)
    return m.energy_expr().subs({I1: i1, I2: i2}).subs(m._subs())


# --------------------------------------------------------------------------- normalisation
def _check_normalised(m):
    # W = 0 in the reference state, and the shear modulus by another route: simple shear
    # F = I + k e1 e2 has I1 = I2 = 3 + k^2 and W = mu k^2 / 2 + O(k^4).
    assert abs(float(sp.N(_W_numeric(m, 3, 3), 30))) < 1e-15
    k = sp.Symbol("k", real=True)
    Fs = sp.Matrix([[1, k, 0], [0, 1, 0], [0, 0, 1]])
    C = Fs.T * Fs
    i1 = C.trace()
    i2 = (i1**2 - (C * C).trace()) / 2
    Wk = _W_numeric(m, i1, i2)
    mu = sp.diff(Wk, k, 2).subs(k, 0)
    assert float(sp.N(mu, 30)) == pytest.approx(1.0, rel=1e-14, abs=1e-14)


def test_normalisation_neo_hookean():
    _check_normalised(ce.NeoHookean())


@settings(max_examples=12)
@given(st.floats(1e-3, 1e8))
def test_normalisation_gent(Jm):
    _check_normalised(ce.Gent(Jm))


@settings(max_examples=12)
@given(st.floats(0.0, 1e3))
def test_normalisation_mooney_rivlin(ratio):
    _check_normalised(ce.MooneyRivlin(ratio))


def test_normalisation_user_laws():
    _check_normalised(UserYeoh())
    _check_normalised(UserFung(2.0))


# --------------------------------------------------------------------------- isotropy
@pytest.mark.parametrize("m", _laws()[:6], ids=LAW_IDS[:6])
def test_isotropy_principal_stretches(m):
    rng = np.random.default_rng(1)
    for _ in range(3):
        l1, l2 = rng.uniform(0.7, 1.4, 2)
        lam = (l1, l2, 1 / (l1 * l2))
        vals = []
        for a, b, c in itertools.permutations(lam):
            vals.append(float(_W_numeric(m, a * a + b * b + c * c, a * a * b * b + b * b * c * c + c * c * a * a)))
        assert max(vals) - min(vals) <= 1e-14 * max(1.0, abs(vals[0]))


@pytest.mark.parametrize("m", [ce.MooneyRivlin(0.7), ce.Gent(5.0)], ids=["mr", "gent"])
def test_isotropy_of_the_cauchy_stress(m):
    # Objectivity/isotropy: sigma(Q F) = Q sigma(F) Q^T and sigma(F Q) = sigma(F) for a rotation Q.
    p = sp.Symbol("p")
    F = axisymmetric_gradient(sp.Rational(11, 10), sp.Rational(1, 5), sp.Rational(-1, 7),
                              (1 / sp.Rational(9, 10) + sp.Rational(1, 5) * sp.Rational(-1, 7)) / sp.Rational(11, 10),
                              sp.Rational(9, 10))
    c, s = sp.Rational(3, 5), sp.Rational(4, 5)
    Q = sp.Matrix([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    sig = stresses(m, F, p)[0].subs(m._subs())
    sigQ = stresses(m, Q * F, p)[0].subs(m._subs())
    sigR = stresses(m, F * Q, p)[0].subs(m._subs())
    assert np.abs(np.array((sigQ - Q * sig * Q.T).evalf(20), dtype=float)).max() < 1e-13
    assert np.abs(np.array((sigR - sig).evalf(20), dtype=float)).max() < 1e-13


# --------------------------------------------------------------------------- Gent
def test_gent_tends_to_neo_hookean_at_rate_one_over_Jm():
    # -Jm/2 log(1 - x/Jm) = x/2 + x^2/(4 Jm) + O(Jm^-2): the difference falls like 1/Jm.
    Jms = np.geomspace(1e2, 1e6, 6)
    x = 1.0
    d = np.array([float(sp.N(_W_numeric(ce.Gent(J), 3 + x, 3) - x / 2, 30)) for J in Jms])
    slope, _ = np.polyfit(np.log(Jms), np.log(d), 1)
    assert slope == pytest.approx(-1.0, abs=2e-3)
    assert d[-1] * Jms[-1] == pytest.approx(x**2 / 4, rel=1e-5)


def test_gent_slender_pressure_tends_to_neo_hookean():
    hv = 0.7
    P_nh = ce.SlenderModel(ce.NeoHookean(), 10.0).uniform_pressure(hv)
    Jms = np.geomspace(1e2, 1e5, 5)
    d = np.array([ce.SlenderModel(ce.Gent(J), 10.0).uniform_pressure(hv) - P_nh for J in Jms])
    slope, _ = np.polyfit(np.log(Jms), np.log(np.abs(d)), 1)
    assert slope == pytest.approx(-1.0, abs=1e-2)


def test_gent_log1p_accuracy_near_reference_state():
    """Compiled Gent energy at Jm = 1e6 near I1 = 3 against mpmath (a naive log loses ~1e-2 relative)."""
    m = ce.Gent(1e6)
    mod = codegen.kernel_module(
        "test-gent-energy", [m.cache_key, "W"],
        lambda: ([codegen.Kernel("W", m.energy_expr(), (I1, I2))], m.parameter_symbols))
    src = open(mod.__file__).read()
    assert "log1p" in src
    par = np.array([1e6])
    mpmath.mp.dps = 50
    worst = 0.0
    for x in (1e-12, 1e-9, 1e-6, 1e-3, 0.5):
        i1 = 3.0 + x
        xe = mpmath.mpf(i1) - 3  # exact excess of the float actually passed
        exact = -mpmath.mpf(1e6) / 2 * mpmath.log1p(-xe / mpmath.mpf(1e6))
        worst = max(worst, abs(mod.W(i1, 3.0, par)[0] - float(exact)) / float(exact))
    assert worst < 4e-16 * 8
    # the symbolic route (Material.W) is accurate too
    assert m.W(3.0 + 1e-9, 3.0) == pytest.approx(float(-mpmath.mpf(1e6) / 2 * mpmath.log1p(
        -(mpmath.mpf(3.0 + 1e-9) - 3) / 10**6)), rel=1e-15)


# --------------------------------------------------------------------------- bad materials
@attrs.define(frozen=True)
class BadOffset(ce.Material):
    def strain_energy(self, I1, I2):
        return (I1 - 3) / 2 + sp.Rational(1, 10)


@attrs.define(frozen=True)
class BadModulus(ce.Material):
    def strain_energy(self, I1, I2):
        return (I1 - 3) + (I2 - 3) / 2


def test_wrong_normalisation_raises_material_error():
    with pytest.raises(ce.MaterialError, match=r"W\(I1=3, I2=3\) = 0\.1"):
        BadOffset()
    with pytest.raises(ce.MaterialError, match=r"initial shear modulus.*3\.0.*expected 1"):
        BadModulus()


@pytest.mark.parametrize("make, name", [
    (lambda: ce.Gent(0.0), "Jm"), (lambda: ce.Gent(-2.0), "Jm"), (lambda: ce.Gent(float("nan")), "Jm"),
    (lambda: ce.Gent(float("inf")), "Jm"), (lambda: ce.MooneyRivlin(-0.1), "ratio"),
    (lambda: ce.MooneyRivlin(float("nan")), "ratio"), (lambda: UserYeoh(c2=float("nan")), "c2"),
])
def test_bad_parameters(make, name):
    with pytest.raises(ValueError, match=name):
        make()


@pytest.mark.parametrize("m", _laws(), ids=LAW_IDS)
def test_material_from_dict_round_trip(m):
    back = material_from_dict(m.to_dict())
    assert type(back) is type(m) and back == m and back.parameters == m.parameters


@attrs.define(frozen=True)
class UserGentVariant(ce.Gent):
    """A user law derived from a built-in one (inherits Gent's ``name = "gent"``)."""

    def strain_energy(self, I1, I2, Jm):
        return super().strain_energy(I1, I2, Jm) + (I2 - 3) * 0  # same W, distinct class


def test_subclass_of_a_builtin_law_round_trips_to_itself():
    m = UserGentVariant(5.0)
    assert type(material_from_dict(m.to_dict())) is UserGentVariant


@pytest.mark.parametrize("d", [{"type": "gent", "Jm": 10.0, "foo": 1.0}, {"Jm": 10.0}])
def test_material_from_dict_bad_keys(d):
    with pytest.raises(ce.MaterialError, match="foo|type"):
        material_from_dict(d)


def test_material_from_dict_unknown_type():
    with pytest.raises(ce.MaterialError, match="unknown material type 'rubber'"):
        material_from_dict({"type": "rubber"})


# --------------------------------------------------------------------------- stresses
def _random_axisymmetric_F(rng):
    rR, rZ, zR, rr = (sp.Rational(int(v * 1000), 1000) for v in (rng.uniform(0.8, 1.3), rng.uniform(-0.3, 0.3),
                                                                     rng.uniform(-0.3, 0.3), rng.uniform(0.8, 1.2)))
    zZ = (1 / rr + rZ * zR) / rR  # det F = (r/R)(rR zZ - rZ zR) = 1 (incompressible)
    F = axisymmetric_gradient(rR, rZ, zR, zZ, rr)
    assert F.det() == 1
    return F


def test_neo_hookean_flat_region_matches_the_paper():
    hh = sp.Symbol("h", positive=True)
    p = sp.Symbol("p")
    # flat region: r_Z = z_R = 0, r_R = r/R = h/h0, z_Z = h0^2/h^2
    sigma, P, Pi, W = stresses(ce.NeoHookean(), axisymmetric_gradient(hh, 0, 0, 1 / hh**2, hh), p)
    assert sp.simplify(sigma[2, 2] - (1 / hh**4 - p)) == 0
    assert sp.simplify(Pi[2, 2] - (sp.Rational(1, 2) / hh**4 - sp.Rational(1, 2) * (2 * hh**2 - 3) - p)) == 0
    assert sp.simplify(sigma[0, 0] - (hh**2 - p)) == 0


@pytest.mark.parametrize("m", _laws(), ids=LAW_IDS)
def test_flat_region_conservation_laws_give_eq_P_and_eq_T(m):
    """Exact route (no slender approximation): in a flat region sigma_rr = -gamma/h fixes p, then
    T = sigma_zz h^2 + 2 gamma h and K = -Pi_ZZ + 3 mu/2 must equal the slender T_u(h) and P(h)."""
    hh = sp.Symbol("h", positive=True)
    p = sp.Symbol("p")
    alpha = sp.Rational(37, 4)  # gamma = alpha in units mu = h0 = 1
    sigma, _, Pi, _ = stresses(m, axisymmetric_gradient(hh, 0, 0, 1 / hh**2, hh), p)
    sigma = sigma.subs(m._subs())
    Pi = Pi.subs(m._subs())
    pv = sp.solve(sp.Eq(sigma[0, 0], -alpha / hh), p)[0]
    T = (sigma[2, 2] * hh**2 + 2 * alpha * hh).subs(p, pv) / alpha
    K = (-Pi[2, 2] + sp.Rational(3, 2)).subs(p, pv) / alpha
    model = ce.SlenderModel(m, float(alpha))
    hv = np.array([0.45, 0.8, 1.0, 1.3, 2.0])
    if isinstance(m, ce.Gent):
        lo, hi = _gent_locking_radii(m.Jm)
        hv = hv[(hv > lo) & (hv < hi)]  # inside the locking range
        assert len(hv) >= 3
    for x in hv:
        assert model.uniform_tension(x) == pytest.approx(float(T.subs(hh, x)), rel=1e-13)
        assert model.uniform_pressure(x) == pytest.approx(float(K.subs(hh, x)), rel=1e-13)


@pytest.mark.parametrize("seed", [0, 1])
def test_cauchy_stress_against_hand_written_laws(seed):
    rng = np.random.default_rng(seed)
    F = _random_axisymmetric_F(rng)
    p = sp.Rational(3, 7)
    B = F * F.T
    I1v = B.trace()
    beta, Jm = sp.Rational(1, 2), sp.Integer(10)
    hand = {
        "nh": (ce.NeoHookean(), B - p * sp.eye(3)),
        "mr": (ce.MooneyRivlin(0.5), -p * sp.eye(3) + B / (1 + beta) - beta / (1 + beta) * B.inv()),
        "gent": (ce.Gent(10.0), -p * sp.eye(3) + B / (1 - (I1v - 3) / Jm)),
    }
    for key, (m, expected) in hand.items():
        sigma = stresses(m, F, p)[0].subs(m._subs())
        err = np.abs(np.array((sigma - expected).evalf(25), dtype=float)).max()
        assert err < 1e-14, key
        assert sigma.is_symmetric() or np.abs(np.array((sigma - sigma.T).evalf(25), dtype=float)).max() < 1e-14


def _dW_dF(m, F):
    f = sp.Matrix(3, 3, sp.symbols("f0:9", real=True))
    C = f.T * f
    i1 = C.trace()
    i2 = (i1**2 - (C * C).trace()) / 2
    WF = m.energy_expr().subs(m._subs()).subs({I1: i1, I2: i2})
    return sp.Matrix(3, 3, lambda i, j: sp.diff(WF, f[3 * i + j])).subs(dict(zip(f, list(F))))


@pytest.mark.parametrize("m", [ce.NeoHookean(), ce.Gent(4.0), UserYeoh()], ids=["nh", "gent", "yeoh"])
def test_pk1_is_dW_dF_minus_p_F_inverse_transpose(m):
    # Independent route: P = dW/dF - p F^{-T} with W(F) differentiated by sympy, det F = 1.
    F = _random_axisymmetric_F(np.random.default_rng(2))
    p = sp.Rational(5, 3)
    sigma, P, Pi, W = stresses(m, F, p)
    P = P.subs(m._subs())
    expected = _dW_dF(m, F) - p * F.inv().T
    assert np.abs(np.array((P - expected).evalf(25), dtype=float)).max() < 1e-13
    # Eshelby: Pi = F^T P - W I with W(F) evaluated independently
    C = F.T * F
    Wv = m.energy_expr().subs(m._subs()).subs({I1: C.trace(), I2: (C.trace()**2 - (C * C).trace()) / 2})
    Pi_expected = F.T * expected - Wv * sp.eye(3)
    assert np.abs(np.array((Pi.subs(m._subs()) - Pi_expected).evalf(25), dtype=float)).max() < 1e-13


def test_pk1_mooney_rivlin_pressure_convention():
    # For W depending on I2 the package's p multiplies I in sigma = -p I + 2 W1 B - 2 W2 B^{-1};
    # the dW/dF form then carries the pressure p + 2 W2 I2 (Cayley-Hamilton, det F = 1).
    m = ce.MooneyRivlin(0.5)
    F = _random_axisymmetric_F(np.random.default_rng(3))
    p = sp.Rational(5, 3)
    P = stresses(m, F, p)[1].subs(m._subs())
    C = F.T * F
    i2 = (C.trace()**2 - (C * C).trace()) / 2
    W2 = 0.5 / (2 * 1.5)
    expected = _dW_dF(m, F) - (p + 2 * W2 * i2) * F.inv().T
    assert np.abs(np.array((P - expected).evalf(25), dtype=float)).max() < 1e-13


# --------------------------------------------------------------------------- slender derivations
def test_neo_hookean_pressure_and_tension_equal_the_papers_nd_P_and_nd_T():
    m = ce.SlenderModel(ce.NeoHookean(), 10.0)
    a = alpha_s_
    nd_P = 1 / (h * sp.sqrt(1 + hp**2)) - hpp / (1 + hp**2) ** sp.Rational(3, 2) + (-1 / (2 * h**4) + 2 * h**2) / a
    nd_T = 2 * h / sp.sqrt(1 + hp**2) + (1 / (2 * h**2) + h**4) / a - pbar_ * h**2
    assert sp.simplify(m.pressure_expr - nd_P) == 0
    assert sp.simplify(m.tension_expr - nd_T) == 0


def test_neo_hookean_uniform_numbers_against_eq_P_eq_T_and_spinodal():
    hv = np.linspace(0.3, 3.0, 10)
    for alpha in (7.0, 31.5):
        m = ce.SlenderModel(ce.NeoHookean(), alpha)
        np.testing.assert_allclose(m.uniform_pressure(hv), 1 / hv + (2 * hv**2 - 1 / (2 * hv**4)) / alpha, rtol=1e-14)
        np.testing.assert_allclose(m.uniform_tension(hv), hv + (hv**-2 - hv**4) / alpha, rtol=1e-14)
        np.testing.assert_allclose(m.spinodal(hv), 2 / hv**3 + 4 * hv**3, rtol=1e-14)
    # the critical point of the paper: alpha_c = sqrt(32) at h_c = 2^(-1/6) is the minimum of alpha_s
    hc = 2 ** (-1 / 6)
    assert m.spinodal(hc) == pytest.approx(math.sqrt(32), rel=1e-15)


@pytest.mark.parametrize("m", _laws(), ids=LAW_IDS)
def test_onset_alpha_s_of_unstretched_cylinder_is_six(m):
    # Linear stability of the stress-free cylinder only sees the initial shear modulus (= 1).
    assert ce.SlenderModel(m, 10.0).spinodal(1.0) == pytest.approx(6.0, rel=1e-14)


@pytest.mark.parametrize("m", _laws(), ids=LAW_IDS)
def test_maxwell_relation_and_spinodal_route(m):
    """dT_u/dh = -h^2 dP/dh (central differences, fitted second order) and
    alpha_s = alpha (1 + h^2 P'(h)) against the alpha_s kernel derived from w directly."""
    alpha = 12.0
    model = ce.SlenderModel(m, alpha)
    k = model.kernels("uniform")
    for hv in (0.85, 1.0, 1.2):  # inside the locking range of Gent(2) too
        steps = np.array([1e-2, 5e-3, 2.5e-3, 1.25e-3])
        target = -hv**2 * k.dP(hv, model.par)
        err = [abs((model.uniform_tension(hv + d) - model.uniform_tension(hv - d)) / (2 * d) - target) for d in steps]
        # second order only if the differences converge to the target (a wrong target saturates)
        order, _ = np.polyfit(np.log(steps), np.log(err), 1)
        assert order == pytest.approx(2.0, abs=0.05)
        d = 1e-3
        D = [(model.uniform_tension(hv + s) - model.uniform_tension(hv - s)) / (2 * s) for s in (d, d / 2)]
        assert (4 * D[1] - D[0]) / 3 == pytest.approx(target, rel=1e-8, abs=1e-9)  # Richardson, O(d^4)
        # dP kernel itself against differences of P (same fitted order)
        errP = [abs((model.uniform_pressure(hv + d) - model.uniform_pressure(hv - d)) / (2 * d) - k.dP(hv, model.par))
                for d in steps]
        assert np.polyfit(np.log(steps), np.log(errP), 1)[0] == pytest.approx(2.0, abs=0.05)
        assert model.spinodal(hv) == pytest.approx(alpha * (1 + hv**2 * k.dP(hv, model.par)), rel=1e-12)


def _gent_locking_radii(Jm):
    # I1 - 3 = Jm with I1 = h^-4 + 2 h^2:  2 u^3 - (3 + Jm) u^2 + 1 = 0, u = h^2
    u = np.roots([2.0, -(3.0 + Jm), 0.0, 1.0])
    u = np.sort(u[np.abs(u.imag) < 1e-12].real)
    u = u[u > 0]
    return math.sqrt(u[0]), math.sqrt(u[-1])


@pytest.mark.parametrize("Jm", [2.0, 10.0])
def test_gent_admissible_range_and_locking(Jm):
    model = ce.SlenderModel(ce.Gent(Jm), 10.0)
    lo, hi = model.admissible_range()
    elo, ehi = _gent_locking_radii(Jm)
    assert lo == pytest.approx(elo, rel=1e-12) and hi == pytest.approx(ehi, rel=1e-12)
    model.check_radius(0.5 * (lo + hi))
    for bad in (hi * 1.001, lo * 0.999):
        with pytest.raises(ce.AdmissibilityError) as e:
            model.check_radius(bad)
        assert f"{lo:.6g} < h < {hi:.6g}" in str(e.value)
    # a pre-stretched base state beyond locking is refused at construction
    with pytest.raises(ce.AdmissibilityError):
        ce.SlenderModel(ce.Gent(Jm), 10.0, prestretch=1.01 / lo**2)


@pytest.mark.parametrize("alpha", [0.0, -1.0, float("nan"), float("inf"), "ten", None])
def test_bad_alpha(alpha):
    with pytest.raises(ValueError, match="alpha"):
        ce.SlenderModel(ce.NeoHookean(), alpha)


@pytest.mark.parametrize("what", ["uniform_pressure", "uniform_tension", "spinodal"])
def test_uniform_numbers_beyond_locking_raise(what):
    model = ce.SlenderModel(ce.Gent(10.0), 10.0)
    lo, hi = _gent_locking_radii(10.0)
    with pytest.raises(ce.AdmissibilityError, match="admissible radii"):
        getattr(model, what)(np.array([1.0, 1.05 * hi]))
