"""Full axisymmetric periodic equilibria (issue 9).

Exact statements, the method's own convergence and an independent reference only: slender numbers
are never used as references (full and slender differ by 0.01-1 %), except where the paper proves
equality (the COAS plateau pair, eq_P and eq_T on plateaus) and at the uniform cylinder.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import capelastic as ce
from capelastic.materials import axisymmetric_gradient, material_from_dict, stresses
from capelastic.models.axisymmetric_cell import AxisymmetricCell, kinematics
from capelastic.models.axisymmetric_fields import diagnostics, transfer
from capelastic.models.axisymmetric_grid import AxialMap
from capelastic.numerics.polynomials import chebfun
from capelastic.numerics.pseudo_transient import solve
from capelastic.solvers.axisymmetric.stability import cutoff

from user_laws import ScaledSurface, Yeoh

REFERENCE = json.loads((Path(__file__).parent / "reference" / "axisymmetric_equilibria.json").read_text())["cases"]
REF = {c["case"]: c for c in REFERENCE}
KEYS = ("r_min", "r_max", "Tbar", "Kbar")
MATERIALS = [ce.NeoHookean(), ce.MooneyRivlin(ratio=0.5), ce.Gent(Jm=10.0), Yeoh(c2=0.05)]


def L_star(alpha, Oh=1.0):
    """Slender fastest wavelength (eq:star) -- the period of the reference cases."""
    return 2 * math.pi * math.sqrt(2 + 3 * math.sqrt(2) * Oh) / math.sqrt(1 - 6 / alpha)


def random_F(rng, n=7):
    """Random axisymmetric gradients with J = 1."""
    rR = np.abs(1 + 0.3 * rng.standard_normal(n)) + 0.3
    a = np.abs(1 + 0.2 * rng.standard_normal(n)) + 0.3
    rZ, zR = 0.3 * rng.standard_normal(n), 0.3 * rng.standard_normal(n)
    return np.stack([rR, rZ, zR, (1 / a + rZ * zR) / rR, a])


def wavy_map(L):
    """A non-uniform smooth map Z(s) = L s/(2 pi) + 0.5 sin s, as a Chebyshev series."""
    (c,), _ = chebfun(lambda s: np.atleast_2d(L * s / (2 * np.pi) + 0.5 * np.sin(s)), 0.0, np.pi)
    return AxialMap(L, c, slender_z=lambda s: L * np.asarray(s) / (2 * np.pi))


def small_cell(material, alpha=10.0, L=20.0, energy=None):
    m = ce.AxisymmetricModel(energy if energy is not None else material, alpha=alpha)
    return AxisymmetricCell(m, wavy_map(L), 5, 8)


# ---------------------------------------------------------------------------------- constitutive
@pytest.mark.parametrize("mat", MATERIALS, ids=lambda m: type(m).__name__)
def test_constitutive_kernel_matches_the_stress_of_the_materials_layer(mat):
    """P = dW/dF from the compiled kernel; its Cauchy stress P F^T equals materials.stresses up to an
    isotropic part (the pressure convention), for every law (user laws included)."""
    m = ce.AxisymmetricModel(mat, alpha=10.0)
    F = random_F(np.random.default_rng(1))
    P, _ = m.constitutive(F)
    syms = sp.symbols("a0:5", real=True)
    sig_s, _, _, _ = stresses(mat, axisymmetric_gradient(*syms), sp.Integer(0))
    f = sp.lambdify([syms, mat.parameter_symbols], sig_s, "numpy")
    for j in range(F.shape[1]):
        rR, rZ, zR, zZ, a = F[:, j]
        Fm = np.array([[rR, 0, rZ], [0, a, 0], [zR, 0, zZ]])
        Pm = np.array([[P[0, j], 0, P[1, j]], [0, P[4, j], 0], [P[2, j], 0, P[3, j]]])
        d = Pm @ Fm.T - np.array(f(F[:, j], list(mat.parameters.values())), dtype=float)
        assert np.allclose(d - np.eye(3) * d[0, 0], 0, atol=1e-11), d


@pytest.mark.parametrize("mat", MATERIALS, ids=lambda m: type(m).__name__)
def test_constitutive_tangent_is_the_derivative(mat):
    m = ce.AxisymmetricModel(mat, alpha=10.0)
    F = random_F(np.random.default_rng(2))
    _, dP = m.constitutive(F)
    h = 1e-6
    for j in range(5):
        e = np.zeros((5, 1))
        e[j] = h
        fd = (m.constitutive(F + e)[0] - m.constitutive(F - e)[0]) / (2 * h)
        assert np.allclose(dP[:, j], fd, rtol=1e-7, atol=1e-7)


def test_gent_beyond_locking_is_an_admissibility_error():
    m = ce.AxisymmetricModel(ce.Gent(Jm=1.0), alpha=10.0)
    with pytest.raises(ce.AdmissibilityError, match="domain"):
        m.constitutive(np.array([[3.0], [0.0], [0.0], [1 / 9], [1 / 3]]))


def test_kinematics_derivatives():
    rng = np.random.default_rng(3)
    u = [0.5 + 0.1 * rng.random(6), 0.1 * rng.standard_normal(6), 0.1 * rng.standard_normal(6),
         0.1 * rng.standard_normal(6), 1 + 0.1 * rng.random(6)]
    t, Zp = rng.random(6), 0.5 + rng.random(6)
    F, dF, d2F = kinematics(*u, t, Zp)
    h = 1e-6
    for i in range(5):
        up = [v.copy() for v in u]
        um = [v.copy() for v in u]
        up[i] += h
        um[i] -= h
        Fp, dFp, _ = kinematics(*up, t, Zp)
        Fm, dFm, _ = kinematics(*um, t, Zp)
        assert np.allclose(dF[:, i], (Fp - Fm) / (2 * h), atol=1e-8)
        d2 = (dFp - dFm) / (2 * h)
        full = np.zeros_like(d2)
        for (f, a, b), val in d2F.items():
            if b == i:
                full[f, a] += val
            if a == i and a != b:
                full[f, b] += val
        assert np.allclose(full, d2, atol=1e-7)


# ---------------------------------------------------------------------------------- discretisation
@pytest.mark.parametrize("mat", [ce.NeoHookean(), ce.MooneyRivlin(ratio=0.5), ce.Gent(Jm=10.0)],
                         ids=lambda m: type(m).__name__)
def test_jacobian_and_residual_are_the_derivatives_of_the_discrete_energy(mat):
    """Analytic Jacobian = finite differences of the residual, residual = gradient of the discrete
    energy (the discretisation is variational), on a non-uniform map."""
    cell = small_cell(mat)
    assert_variational(cell, cell.uniform_state() + 1e-2 * np.random.default_rng(4).standard_normal(cell.n_dof))


def assert_variational(cell, x):
    """The analytic Jacobian of ``cell`` at x equals central differences of its residual, and the
    displacement rows of the residual are the gradient of its discrete energy; returns J."""
    R, J = cell.residual_and_jacobian(x)
    h = 1e-6
    Jfd = np.empty_like(J)
    grad_err = 0.0
    ndisp = cell.field_slices()["p"].start
    for i in range(cell.n_dof):
        e = np.zeros(cell.n_dof)
        e[i] = h
        Jfd[:, i] = (cell.residual(x + e) - cell.residual(x - e)) / (2 * h)
        if i < ndisp:
            grad_err = max(grad_err, abs((cell.energy(x + e) - cell.energy(x - e)) / (2 * h) - R[i]))
    assert np.max(np.abs(J - Jfd)) < 1e-6 * np.max(np.abs(J))
    assert grad_err < 1e-6
    return J


@pytest.mark.parametrize("energy", [ce.NeoHookean(), ce.MooneyRivlin(ratio=0.5), ce.Gent(Jm=10.0), Yeoh(c2=0.05),
                                    ScaledSurface() + ce.ElasticEnergy(ce.NeoHookean()),
                                    ce.SurfaceEnergy(gamma=2.0) + ce.ElasticEnergy(ce.Gent(Jm=10.0))],
                         ids=["NeoHookean", "MooneyRivlin", "Gent", "Yeoh", "ScaledSurface", "gamma=2"])
def test_the_cylinder_is_an_exact_discrete_equilibrium(energy):
    """The unperturbed cylinder makes the residual vanish on any map; its T and K equal the uniform
    tension and pressure of the slender model at h = 1 (where the two models coincide exactly),
    which fixes the normalisations of Tbar and Kbar for any surface energy."""
    alpha = 20.0
    cell = small_cell(None, alpha=alpha, energy=energy)
    x = cell.uniform_state()
    assert np.max(np.abs(cell.residual(x))) < 1e-12
    d = diagnostics(cell, x)
    slender = ce.SlenderModel(energy, alpha)
    assert abs(d["r_min"] - 1) < 1e-14 and abs(d["r_max"] - 1) < 1e-14
    assert abs(d["Tbar"] - float(slender.uniform_tension(1.0))) < 1e-13 and d["Tbar_spread"] < 1e-13
    assert abs(d["Kbar"] - float(slender.uniform_pressure(1.0))) < 1e-13 and d["Kbar_spread"] < 1e-13
    assert abs(d["volume_error"]) < 1e-12


def smooth_tilt(cell, amp=0.3):
    r"""A smooth tilt :math:`\delta = a (1 - t) \sin 2s` at the nodes of w (zero on the surface)."""
    g = cell.grid
    return amp * (1 - cell.radial.t_z)[:, None] * np.sin(2 * g.s[g.odd_nodes])[None, :]


def tilted(cell, amp=0.3):
    return AxisymmetricCell(cell.model, cell.map, cell.radial.n, cell.grid.N, tilt=smooth_tilt(cell, amp))


def test_tilted_map_residual_and_jacobian_are_the_derivatives_of_the_discrete_energy():
    """A map of the (R, Z) plane, Z = Z(s) + delta(t, s): the residual is still the gradient of the
    discrete energy and the Jacobian its Hessian (the chain rule of b_t - tau b_s, z_t - tau z_s
    and the per-point metric), and the cylinder is still an exact equilibrium with the same
    energy (the map is a coordinate choice)."""
    plain = small_cell(ce.NeoHookean())
    cell = tilted(plain)
    assert np.ptp(cell.tau["e"]) > 0.1 and cell.metric["e"].shape == (cell.radial.n, len(cell.grid.s))
    x0 = cell.uniform_state()
    assert np.max(np.abs(cell.residual(x0))) < 1e-12
    assert abs(cell.energy(x0) - plain.energy(plain.uniform_state())) < 1e-12 * abs(cell.energy(x0))
    x = x0 + 1e-2 * np.random.default_rng(5).standard_normal(cell.n_dof)
    J = assert_variational(cell, x)
    ndisp = cell.field_slices()["p"].start
    assert np.max(np.abs(cell.constraint_jacobian(x) - J[ndisp:, :ndisp])) < 1e-12 * np.max(np.abs(J))


def test_tilted_map_gives_the_same_equilibrium():
    """The periodic equilibrium (alpha = 10, one fastest wavelength, n = 8, N = 48) transferred to
    a tilted map of the same cell and solved there again: the same energy and radii to the
    discretisation error, and the volume L/2 of the half cell exactly (the constraint is
    map-independent)."""
    from capelastic.models.axisymmetric_fields import FieldEvaluator

    m = ce.AxisymmetricModel(ce.NeoHookean(), 10.0)
    L = 24.843762769215
    st = m.periodic_state(L, n=8, N=48, tol=1.0, max_refinements=0)
    c0, g = st.cell, st.cell.grid
    # half the tilt that puts the s-lines on the lines of constant current z (the experiment of
    # docs/axisymmetric-dynamics.md): nodes of w at the current z of the surface node
    zeta = FieldEvaluator(c0, st.unknowns, t=[1.0]).primitives(g.s[g.odd_nodes][None, :])["z"][0]
    s_line = FieldEvaluator(c0, st.unknowns, t=c0.radial.t_z).solve_z(zeta)
    d = 0.5 * (c0.Z_of_s(s_line) - c0.Zk[g.odd_nodes][None, :])
    d[-1] = 0.0
    assert np.max(np.abs(d)) > 0.1
    cell = AxisymmetricCell(m, c0.map, 8, 48, tilt=d)
    x0 = transfer(st.cell, st.unknowns, cell)
    x, info = solve(cell, x0, relaxation_time=1.0 / cell.coef)
    assert info["merit"] < 1e-8
    b = FieldEvaluator(cell, x, t=[1.0]).ev_cos("b", np.array([[0.0, np.pi]]))[0]  # bead centre, neck
    r_max, r_min = np.sqrt(2 * b)
    assert abs(r_min - st.r_min) < 1e-11 and abs(r_max - st.r_max) < 1e-11
    E, E0 = cell.energy(x), st.cell.energy(st.unknowns)
    assert abs(E - E0) < 1e-9 * abs(E0)
    assert abs(E - E0) > 0  # a different discretisation, not the same numbers
    # the volume of the half cell: 2 int q z_s ds on the surface, the same expression for any map
    fs = cell.primitives(cell.unpack(x), "s")
    assert abs(np.sum(cell.weights["s"] * 2 * fs["b"] * fs["zs"]) - L / 2) < 1e-12 * L


def test_a_tilted_cell_is_refused_where_it_is_not_supported():
    from capelastic.models.axisymmetric_dynamics import AxisymmetricDynamics
    from capelastic.models.axisymmetric_fields import FieldEvaluator

    plain = small_cell(ce.NeoHookean())
    cell = tilted(plain)
    x = cell.uniform_state()
    with pytest.raises(ValueError, match="statics only"):
        AxisymmetricDynamics(cell, 1.0)
    with pytest.raises(ValueError, match="from a tilted cell"):
        transfer(cell, x, plain)
    with pytest.raises(ValueError, match="surface"):
        FieldEvaluator(cell, x, t=[0.5])
    FieldEvaluator(cell, x, t=[1.0])  # the surface is untilted
    d = smooth_tilt(plain)
    with pytest.raises(ValueError, match="shape"):
        AxisymmetricCell(plain.model, plain.map, 5, 8, tilt=d[:, :-1])
    d[-1] = 0.1
    with pytest.raises(ValueError, match="surface row"):
        AxisymmetricCell(plain.model, plain.map, 5, 8, tilt=d)
    with pytest.raises(ValueError, match="folds"):
        AxisymmetricCell(plain.model, plain.map, 5, 8, tilt=smooth_tilt(plain, amp=40.0))
    with pytest.raises(ValueError, match="global axial bases"):
        AxisymmetricCell(plain.model, plain.map, 5, 16, basis="elements", tilt=np.zeros((5, 15)))


def test_below_the_marginal_wavelength_a_perturbed_cylinder_relaxes_back():
    """For L < 2 pi/q_m of the full model the cylinder is the only state: Newton from a bulge
    returns to it."""
    alpha = 20.0
    m = ce.AxisymmetricModel(ce.NeoHookean(), alpha)
    L = 0.8 * 2 * math.pi / cutoff(m)
    cell = AxisymmetricCell(m, AxialMap.uniform(L), 6, 16)
    f = cell.unpack(cell.uniform_state())
    f["b"][:] *= (1 + 0.05 * np.cos(cell.grid.s)) ** 2
    x, info = solve(cell, cell.pack(f["b"], f["w"], f["p"]))
    assert np.max(np.abs(cell.unpack(x)["b"] - 0.5)) < 1e-10
    assert info["history"]


# ---------------------------------------------------------------------------------- bad input
def test_bad_input_is_a_clear_error():
    m = ce.AxisymmetricModel(ce.NeoHookean(), 20.0)
    with pytest.raises(ValueError, match="period"):
        m.periodic_state(-1.0)
    with pytest.raises(ValueError, match="period"):
        m.periodic_state(float("nan"))
    Lm = 2 * math.pi / cutoff(m)
    with pytest.raises(ce.NoSolutionError, match="marginal wavelength"):
        m.periodic_state(0.9 * Lm)
    with pytest.raises(ce.NoSolutionError, match="onset"):
        ce.AxisymmetricModel(ce.NeoHookean(), 5.0).periodic_state(30.0)
    with pytest.raises(ValueError, match="finite alpha"):
        ce.AxisymmetricModel(ce.NeoHookean(), math.inf).periodic_state(30.0)
    with pytest.raises(ValueError, match="n="):
        m.periodic_state(18.0, n=2)
    with pytest.raises(ValueError, match="N="):
        m.periodic_state(18.0, N="many")
    with pytest.raises(ValueError, match="tol"):
        m.periodic_state(18.0, tol=0.0)


def test_a_tolerance_that_cannot_be_met_raises_with_diagnostics():
    m = ce.AxisymmetricModel(ce.NeoHookean(), 20.0)
    with pytest.raises(ce.ConvergenceError, match="error estimate") as e:
        m.periodic_state(REF["nh_a20"]["period"], n=6, N=32, tol=1e-14, max_refinements=1)
    assert e.value.diagnostics["levels"] and e.value.diagnostics["error_estimate"] > 1e-14


def test_newton_failure_reports_its_history():
    """The shared solver raises ConvergenceError with the history when no step is acceptable."""

    class Bad:
        def residual(self, x):
            return np.array([x[0] ** 2 + 1.0])

        def residual_and_jacobian(self, x):
            return self.residual(x), np.array([[2 * x[0]]])

        merit = staticmethod(lambda R: float(np.max(np.abs(R))))
        residual_norms = staticmethod(lambda R: {"max": float(np.max(np.abs(R)))})
        step_scale = staticmethod(lambda: np.ones(1))
        constraint_slice = staticmethod(lambda: slice(0, 0))
        relative_change = staticmethod(lambda x, dx: 0.0)

    with pytest.raises(ce.ConvergenceError) as e:
        solve(Bad(), np.array([1.0]), max_iter=20)
    assert "history" in e.value.diagnostics
    # x = 0 after one Newton step: J = 0 is a zero pivot, an error that says so (LAPACK only warns)
    assert "singular Jacobian at iteration 1" in str(e.value)


def test_energies_the_full_model_cannot_take_are_refused():
    from capelastic.models.axisymmetric_cell import surface_coefficient

    import attrs

    @attrs.frozen
    class RadiusDependent(ce.SurfaceEnergy):
        def area_density(self, gamma=1):
            return gamma * (1 + sp.Symbol("h"))

    m = ce.AxisymmetricModel(RadiusDependent() + ce.ElasticEnergy(ce.NeoHookean()), 20.0)
    with pytest.raises(ValueError, match="constant surface energy"):
        surface_coefficient(m)


# ---------------------------------------------------------------------------------- the reference
FAST_CASES = ["nh_a10", "nh_a20", "nh_a50", "gent10_a50"]


@pytest.fixture(scope="module")
def states():
    out = {}
    for name in FAST_CASES:
        c = REF[name]
        m = ce.AxisymmetricModel(material_from_dict(c["material"]), alpha=c["alpha"])
        out[name] = m.periodic_state(c["period"])
    return out


@pytest.mark.parametrize("name", FAST_CASES)
def test_independent_reference_values(states, name):
    """r_min, r_max, Tbar, Kbar at the default resolution against the independent spectral-element
    computation (tests/reference, error <= 1.5e-12): within 1e-9, and within the state's own
    error estimate (which is therefore not optimistic)."""
    s, c = states[name], REF[name]
    err = max(abs(getattr(s, k) - c[k]) for k in KEYS)
    assert err < 1e-9
    assert err <= s.error_estimate + 2e-12
    assert s.error_estimate <= s.tolerance == 1e-9


@pytest.mark.parametrize("name", FAST_CASES)
def test_conservation_volume_and_mirror_symmetry(states, name):
    """genT constant along z and eshelby along Z (spreads below 1e-9 at the default resolution), the
    volume of the cylinder, mirror planes at z = 0 and L/2."""
    s = states[name]
    assert s.Tbar_spread < 1e-9 and s.Kbar_spread < 1e-9
    assert abs(s.volume_error) < 1e-12 * s.wavelength
    z = np.linspace(0, s.wavelength, 41)
    assert np.max(np.abs(s.tension(z) - s.Tbar)) < 1e-9
    assert np.max(np.abs(s.eshelby(z) - s.Kbar)) < 1e-9
    zz, hh = s.surface(201)
    assert zz[0] == 0.0 and abs(zz[100] - s.wavelength / 2) < 1e-12 and abs(zz[-1] - s.wavelength) < 1e-12
    assert np.allclose(hh, hh[::-1], atol=1e-14)
    assert abs(s.h(0.3) - s.h(s.wavelength - 0.3)) < 1e-13
    assert abs(s.h(s.wavelength / 2) - s.r_min) < 1e-12 and abs(s.h(0.0) - s.r_max) < 1e-12


@pytest.mark.slow
@pytest.mark.parametrize("name", ["nh_a100", "nh_a10.08_long"])
def test_independent_reference_values_slow(name):
    c = REF[name]
    m = ce.AxisymmetricModel(material_from_dict(c["material"]), alpha=c["alpha"])
    s = m.periodic_state(c["period"])
    err = max(abs(getattr(s, k) - c[k]) for k in KEYS)
    assert err < 1e-9 and err <= s.error_estimate + 2e-12
    assert s.Tbar_spread < 1e-9 and s.Kbar_spread < 1e-9


def test_long_period_converges_to_the_coas_pair():
    """alpha = 10.08, period 8 lambda*: thread and bulge are plateaus whose Tbar, Kbar and thread
    radius equal the slender COAS pair to 1e-8 (the paper's exactness claim: eq_P and eq_T hold
    exactly on plateaus).  The bulge radius is not a test: at this period its plateau is finite
    (r_max - h2 = -1.3e-8 for both the full and the independent computation; the slender state of
    the same period has h_max - h2 = -3.8e-8)."""
    alpha = 10.08
    co = ce.SlenderModel(ce.NeoHookean(), alpha).coexistence()
    s = ce.AxisymmetricModel(ce.NeoHookean(), alpha).periodic_state(REF["nh_a10.08_long"]["period"], n=8, N=96,
                                                                     tol=1e-8)
    assert abs(s.Tbar - co.Tbar) < 1e-8
    assert abs(s.Kbar - co.pbar) < 1e-8
    assert abs(s.r_min - co.h1) < 1e-8
    assert 0 < co.h2 - s.r_max < 1e-7


# ---------------------------------------------------------------------------------- convergence
@pytest.fixture(scope="module")
def a20_model():
    return ce.AxisymmetricModel(ce.NeoHookean(), 20.0)


def _err(s, c):
    return max(abs(getattr(s, k) - c[k]) for k in KEYS)


def test_geometric_convergence_in_n(a20_model):
    """At fixed N = 64 (axially resolved), the error against the reference falls geometrically with
    the radial nodes: more than a decade per two nodes from n = 4 to 8 (measured: 70x per step)."""
    c = REF["nh_a20"]
    e = [_err(a20_model.periodic_state(c["period"], n=n, N=64, tol=1.0), c) for n in (4, 6, 8)]
    assert e[0] > 10 * e[1] > 100 * e[2], e


def test_geometric_convergence_in_N(a20_model):
    """At n = 12, the error falls geometrically in N (fitted decades per node > 0.1 from 32 to 56)."""
    c = REF["nh_a20"]
    Ns = np.array([32, 40, 48, 56])
    e = np.array([_err(a20_model.periodic_state(c["period"], n=12, N=int(N), tol=1.0), c) for N in Ns])
    slope = -np.polyfit(Ns, np.log10(e), 1)[0]
    assert slope > 0.1, (e, slope)
    assert np.all(np.diff(e) < 0), e


def test_the_pressure_on_the_axis_converges(a20_model):
    """No spurious pressure modes: p on the axis at the neck and bead planes converges geometrically
    in n (successive differences over n = 4, 6, 8, 10 shrink by > 100x per step; measured 1e-3,
    3e-6, 8e-9)."""
    c = REF["nh_a20"]
    p = np.array([[s.p_axis_neck, s.p_axis_bead] for s in
                  (a20_model.periodic_state(c["period"], n=n, N=64, tol=1.0) for n in (4, 6, 8, 10))])
    d = np.max(np.abs(np.diff(p, axis=0)), axis=1)
    assert d[0] > 100 * d[1] > 1e4 * d[2], d


def test_refinement_is_automatic(a20_model):
    """A coarse start whose estimate misses tol is refined (in n or N) until it meets it."""
    c = REF["nh_a20"]
    s = a20_model.periodic_state(c["period"], n=8, N=40, tol=1e-9, max_refinements=4)
    assert s.error_estimate <= 1e-9 and (s.n, s.N) != (8, 40)
    assert len(s.history) > 2 and _err(s, c) < 1e-9


# ---------------------------------------------------------------------------------- results, selection, CLI
def test_selected_state_is_the_state_at_the_full_fastest_wavelength(a20_model):
    fm = a20_model.fastest_mode(1.0)
    s = a20_model.selected_state(1.0, n=8, N=56, tol=1e-7)
    from capelastic.results.axisymmetric import AxisymmetricSelectedState

    assert isinstance(s, AxisymmetricSelectedState)
    assert s.wavelength == pytest.approx(2 * math.pi / fm.q, rel=1e-14) and s.Oh == 1.0 and s.q == fm.q
    assert s.r_max > 1 > s.r_min and s.error_estimate <= 1e-7


def test_hdf5_round_trip_evaluates_as_computed(tmp_path, states):
    from capelastic.results import read_result

    s = states["gent10_a50"]
    path = s.to_hdf5(tmp_path / "state.h5")
    r = read_result(path)
    assert type(r) is type(s) and r.material == s.material
    for k in KEYS + ("error_estimate", "tolerance", "volume", "sphericity", "p_axis_neck"):
        assert getattr(r, k) == getattr(s, k)
    assert np.array_equal(r.unknowns, s.unknowns) and r.history == s.history
    z = np.linspace(0, s.wavelength / 2, 7)
    assert np.array_equal(r.tension(z), s.tension(z)) and np.array_equal(r.h(z), s.h(z))
    f = r.fields(5, 9)
    assert f["r"].shape == (5, 9) and np.allclose(f["J"], 1, atol=1e-4)
    assert r.provenance["capelastic_version"] == ce.__version__


def test_cli_equilibrium_axisymmetric(tmp_path):
    import subprocess
    import sys

    out = tmp_path / "s.h5"
    cmd = [sys.executable, "-m", "capelastic", "equilibrium", "--model", "axisymmetric", "--alpha", "20",
           "--period", str(REF["nh_a20"]["period"]), "--n", "8", "--N", "56", "--tol", "1e-7", "-o", str(out),
           "--plot", str(tmp_path / "s.png"), "--json"]
    r = subprocess.run(cmd, capture_output=True, text=True, check=True)
    d = json.loads(r.stdout)
    assert d["model"] == "axisymmetric" and abs(d["r_min"] - REF["nh_a20"]["r_min"]) < 1e-7
    assert out.exists() and (tmp_path / "s.png").exists()
    bad = subprocess.run(cmd[:7] + ["5", "--period", "30", "-o", str(tmp_path / "bad.h5"), "--json"], capture_output=True, text=True)
    assert bad.returncode == 2 and json.loads(bad.stdout)["error"] == "NoSolutionError"


# ---------------------------------------------------------------------------------- properties
def _law(kind, p):
    return {"nh": ce.NeoHookean(), "gent": ce.Gent(Jm=5.0 + 45.0 * p), "mr": ce.MooneyRivlin(ratio=p),
            "yeoh": Yeoh(c2=0.1 * p)}[kind]


def _property(alpha, frac, kind, p):
    """T and K constant along the state to 1e-8, the cylinder's volume, mirror symmetry."""
    mat = _law(kind, p)
    m = ce.AxisymmetricModel(mat, alpha)
    Lm = 2 * math.pi / cutoff(m)
    L = Lm + frac * (4 * L_star(alpha) - Lm)
    try:
        # 1e-8 over the whole range needs a third refinement at some points (measured: Mooney-Rivlin
        # ratio 0.98 at alpha = 135, L = 30 ends at 1.03e-8 after two, 2.9e-10 at (18, 192) after three)
        s = m.periodic_state(L, tol=1e-8, map_tol=1e-8, max_refinements=3)
    except ce.NoSolutionError:
        # between the full and the slender marginal wavelengths the slender guess does not exist
        assert L < 1.05 * Lm
        return
    assert s.Tbar_spread < 1e-8 and s.Kbar_spread < 1e-8
    assert abs(s.volume_error) < 1e-12 * L
    zz, hh = s.surface(101)
    assert np.allclose(hh, hh[::-1], atol=1e-13) and s.r_max > 1 > s.r_min


@settings(max_examples=3, deadline=None, derandomize=True, suppress_health_check=list(HealthCheck))
@given(alpha=st.floats(7.0, 200.0), frac=st.floats(0.05, 1.0), kind=st.sampled_from(["nh", "gent", "mr", "yeoh"]),
       p=st.floats(0.0, 1.0))
def test_property_conservation_short(alpha, frac, kind, p):
    _property(alpha, frac, kind, p)


@pytest.mark.slow
@settings(max_examples=25, deadline=None, suppress_health_check=list(HealthCheck))
@given(alpha=st.floats(7.0, 200.0), frac=st.floats(0.02, 1.0), kind=st.sampled_from(["nh", "gent", "mr", "yeoh"]),
       p=st.floats(0.0, 1.0))
def test_property_conservation_long(alpha, frac, kind, p):
    _property(alpha, frac, kind, p)
