"""Spectral elements along the axis: the grid, the sparse cell, and the paper's clamped domain on it.

References: the global Legendre-Gauss-Lobatto grid (one element is that grid, to rounding), finite
differences of the residual, exactness of the composite Lobatto rule, interpolation orders, and the
Lobatto run of the same transient (an independent basis).
"""

from __future__ import annotations

import numpy as np
import pytest

import capelastic as ce
import capelastic.numerics.spectral_elements as se
from capelastic.models.axisymmetric_cell import AxisymmetricCell
from capelastic.models.axisymmetric_grid import AxialMap
from capelastic.numerics.lobatto import LobattoGrid
from capelastic.numerics.spectral_elements import ElementGrid


@pytest.fixture(scope="module")
def nh10():
    return ce.AxisymmetricModel(ce.NeoHookean(), 10.0)


# --------------------------------------------------------------------------- the grid
@pytest.mark.parametrize("right", ["clamp", "mirror"])
def test_one_element_is_the_lobatto_grid(right):
    g, lob = ElementGrid(8, right), LobattoGrid(8, right)
    assert g.K == 1 and g.layers == 0
    assert np.array_equal(g.s, lob.s) and np.array_equal(g.weights, lob.weights)
    for name in ("Ie", "De", "Eo", "Do"):
        assert np.array_equal(getattr(g, name).toarray(), getattr(lob, name))
    assert (g.clamped is None) == (lob.clamped is None)


def test_clamped_grid_is_graded_geometrically():
    g = ElementGrid(96, "clamp")  # 12 elements, 3 geometric layers at s = pi
    assert g.layers == 3
    h = g.h
    # 9 equal slots, the last one split into a(1 - r), a r(1 - r), a r^2 (1 - r), a r^3
    assert np.allclose(h[:8], h[0]) and h.sum() == pytest.approx(np.pi, rel=1e-15)
    assert h[8:].sum() == pytest.approx(h[0], rel=1e-14)
    assert np.allclose(h[9:11] / h[8:10], g.ratio) and h[-1] == pytest.approx(h[0] * g.ratio**3, rel=1e-12)
    assert ElementGrid(96, "mirror").layers == 0  # a mirror plane is smooth


@pytest.mark.parametrize("right", ["clamp", "mirror"])
def test_composite_lobatto_rule_is_exact_to_degree_2p_minus_1(right):
    g = ElementGrid(48, right)
    # a different polynomial on every element: exact integrals by element
    rng = np.random.default_rng(0)
    c = rng.standard_normal((g.K, 2 * g.p))  # degree 2p - 1 in the local coordinate
    e = np.repeat(np.arange(g.K), g.p + 1)  # an element end is a point of both elements: its own one
    vals = np.polynomial.legendre.legval(np.tile(g.x, g.K), c[e].T, tensor=False)
    exact = (g.h / 2) * 2 * c[:, 0]  # int_{-1}^{1} P_0 = 2, higher P_m integrate to 0
    assert np.sum(g.weights * vals) == pytest.approx(exact.sum(), abs=1e-13)


def test_interpolation_converges_at_order_p_plus_1():
    f = lambda s: np.exp(np.cos(s)) * np.sin(2 * s) + 0.5  # noqa: E731
    df = lambda s: np.exp(np.cos(s)) * (2 * np.cos(2 * s) - np.sin(s) * np.sin(2 * s))  # noqa: E731
    ss = np.linspace(0.0, np.pi, 2001)
    errs, derrs, Ks = [], [], []
    for N in (32, 64, 128):
        g = ElementGrid(N, "mirror")
        c = g.even_series(f(g.s[g.even_nodes]))
        errs.append(np.abs(g.eval_even(c, ss) - f(ss)).max())
        derrs.append(np.abs(g.eval_even(c, ss, 1) - df(ss)).max())
        Ks.append(g.K)
        assert np.abs(g.even_values(c) - f(g.s[g.even_nodes])).max() < 1e-14
    order = -np.polyfit(np.log(Ks), np.log(errs), 1)[0]
    dorder = -np.polyfit(np.log(Ks), np.log(derrs), 1)[0]
    assert order > 8.0 and dorder > 7.0  # p + 1 = 9 and p = 8


def test_discrete_map_and_pressure_modes():
    g = ElementGrid(64, "clamp")
    ss = np.linspace(0.0, np.pi, 777)
    metric = 1 + 0.3 * g.s**2  # a polynomial of degree 2: the piecewise interpolant is exact
    c = g.metric_series(metric)
    assert np.abs(g.map_Z(c, ss) - (ss + 0.1 * ss**3)).max() < 1e-13
    # rounding of the coefficients times the derivative's scale p^2 (2 / h) on the shortest layer
    assert np.abs(g.map_dZ(c, ss, 1) - 0.6 * ss).max() < 10 * np.finfo(float).eps * g.p**2 * 2 / g.h.min()
    Np = g.pressure_count(2)
    assert Np == g.K * (g.p - 1)
    Cp = g.pressure_values(Np).toarray()
    assert np.abs(g.pressure_coefficients(Cp, Np) - np.eye(Np)).max() < 1e-13
    assert g.top_modes(2 * (g.p + 1)).sum() == 4  # the two highest degrees of each element


def test_whole_period_grid_wraps_and_converges_at_order_p_plus_1():
    """right="none": s in [0, 2 pi], node N is node 0 (every node one b and one w unknown); the
    interpolant of a periodic function is continuous through s = 0 = 2 pi, converges at order
    p + 1 (its derivative at p), and the composite Lobatto rule integrates it spectrally."""
    from scipy.special import i0

    f = lambda s: np.exp(np.sin(s)) + np.cos(3 * s)  # noqa: E731
    df = lambda s: np.cos(s) * np.exp(np.sin(s)) - 3 * np.sin(3 * s)  # noqa: E731
    ss = np.linspace(0.0, 2 * np.pi, 3001)
    errs, derrs, Ks = [], [], []
    for N in (32, 64, 128):
        g = ElementGrid(N, "none")
        assert g.span == 2 * np.pi and g.s[-1] == 2 * np.pi and g.clamped is None and g.layers == 0
        assert len(g.even_nodes) == len(g.odd_nodes) == N and g.Ie.shape == g.Eo.shape == (g.nq, N)
        assert g.weights.sum() == pytest.approx(2 * np.pi, rel=1e-15)
        c = g.even_series(f(g.s[g.even_nodes]))
        assert np.abs(g.De @ np.ones(N)).max() < 1e-11  # a translation has no derivative
        errs.append(np.abs(g.eval_even(c, ss) - f(ss)).max())
        derrs.append(np.abs(g.eval_even(c, ss, 1) - df(ss)).max())
        Ks.append(g.K)
        # int_0^2pi exp(sin s) ds = 2 pi I0(1); the cosine integrates to zero
        assert abs(np.sum(g.weights * f(g.s)) - 2 * np.pi * i0(1.0)) < [1e-6, 1e-10, 1e-13][len(Ks) - 1]
    order = -np.polyfit(np.log(Ks), np.log(errs), 1)[0]
    dorder = -np.polyfit(np.log(Ks), np.log(derrs), 1)[0]
    assert order > 8.0 and dorder > 7.0
    with pytest.raises(ValueError, match="0 to 6.28"):
        ElementGrid(16, "none", edges=[0.0, 1.0, np.pi])


@pytest.mark.parametrize("kw,match", [(dict(N=20), "multiple"), (dict(N=4), "multiple"), (dict(N=64, p=2), "p=2"),
                                      (dict(N=64, right="open"), "right"), (dict(N=64, layers=8), "layers"),
                                      (dict(N=64, ratio=1.5), "ratio")])
def test_bad_grid_input(kw, match):
    with pytest.raises(ValueError, match=match):
        ElementGrid(**kw)


# --------------------------------------------------------------------------- the sparse cell
def _perturbed(cell, rng, amp=1e-2):
    x = cell.uniform_state()
    scale = np.ones(cell.n_dof)
    scale[cell.field_slices()["p"]] = 10.0
    return x + amp * rng.standard_normal(cell.n_dof) * scale


@pytest.mark.parametrize("ends", ["clamp", "mirror"])
def test_one_element_cell_is_the_lobatto_cell(nh10, ends):
    """Same energy, same displacement rows and Jacobian; the constraint rows differ only by the
    per-mode row weights of the element pressure."""
    lob = AxisymmetricCell(nh10, AxialMap.uniform(24.0), 6, 8, ends=ends, basis="lobatto")
    el = AxisymmetricCell(nh10, AxialMap.uniform(24.0), 6, 8, ends=ends, basis="elements")
    assert el.sparse and not lob.sparse and el.n_dof == lob.n_dof
    x = _perturbed(lob, np.random.default_rng(1))
    assert el.energy(x) == pytest.approx(lob.energy(x), rel=1e-14)
    RL, JL = lob.residual_and_jacobian(x)
    RE, JE = el.residual_and_jacobian(x)
    JE = JE.toarray()
    nu = lob.offsets["p"]
    sc = (el.p_row_weight / lob.p_row_weight).ravel()
    assert np.abs(RL[:nu] - RE[:nu]).max() < 1e-13
    assert np.abs(RL[nu:] - RE[nu:] * sc).max() < 1e-14
    assert np.abs(JL[:nu] - JE[:nu]).max() < 1e-12 * np.abs(JL).max()
    assert np.abs(JL[nu:] - JE[nu:] * sc[:, None]).max() < 1e-12 * np.abs(JL[nu:]).max()


@pytest.mark.parametrize("ends", ["clamp", "mirror", "none"])
def test_sparse_jacobian_is_the_derivative_of_the_residual(nh10, ends):
    cell = AxisymmetricCell(nh10, AxialMap.uniform(24.0), 6, 64, ends=ends, basis="elements")
    rng = np.random.default_rng(2)
    x = _perturbed(cell, rng, 1e-3)
    R, J = cell.residual_and_jacobian(x)
    assert np.abs(cell.residual(cell.uniform_state())).max() < 1e-13  # the exact cylinder
    Jd = J.toarray()
    assert J.nnz < 0.2 * cell.n_dof**2  # block banded
    for _ in range(3):
        d = rng.standard_normal(cell.n_dof)
        # central differences, Richardson-extrapolated: O(e^4) (the graded layers are short, so
        # the residual's third derivatives are large there)
        c1, c2 = ((cell.residual(x + e * d) - cell.residual(x - e * d)) / (2 * e) for e in (1e-5, 5e-6))
        fd = (4 * c2 - c1) / 3
        assert np.abs(fd - J @ d).max() < 1e-8 * np.abs(fd).max()
    nu = cell.offsets["p"]
    assert np.abs(Jd[:nu, :nu] - Jd[:nu, :nu].T).max() < 1e-12 * np.abs(Jd).max()  # a Hessian
    assert np.array_equal(cell.constraint_jacobian(x).toarray(), Jd[nu:, :nu])
    # the cached sparsity pattern: a second assembly at another state is the same as a fresh cell's
    x2 = _perturbed(cell, rng, 1e-3)
    fresh = AxisymmetricCell(nh10, AxialMap.uniform(24.0), 6, 64, ends=ends, basis="elements")
    assert np.array_equal(cell.jacobian(x2).toarray(), fresh.jacobian(x2).toarray())


# --------------------------------------------------------------------------- the paper's domain
_PAPER_KW = dict(Oh=1.0, length=10.0, boundary="paper", n=6, amplitude=0.05, mode=2, t_end=5.0, steady_tol=0.0,
                 dt=0.05, space_tol=1e3)


@pytest.fixture(scope="module")
def lobatto_reference(nh10):
    """The transient on the global Lobatto basis, converged to ~5e-13 at N = 48 (see
    test_axisymmetric_dynamics)."""
    return nh10.evolve(N=48, **_PAPER_KW)


def test_elements_reproduce_the_lobatto_run_of_the_paper_domain(nh10, lobatto_reference):
    """The clamped domain on graded spectral elements: the clamp, the volume 2L and the energy law
    hold, and the transient converges to the Lobatto one (measured h errors 4.8e-8, 6.8e-9, 3.7e-10
    at N = 32, 48, 64)."""
    ref = lobatto_reference
    errs = {}
    for N in (32, 48, 64):
        r = nh10.evolve(N=N, basis="elements", N_max=N, **_PAPER_KW)
        assert r.status == "t_end" and r.params["basis"] == "elements" and r.stats["final_grid"] == [6, N]
        assert np.abs(r.snapshot_h[:, -1] - 1.0).max() < 1e-14  # h = h0 at the clamp
        assert np.abs(r.volume - 20.0).max() < 1e-10 * 20.0
        E = r.energy
        assert np.all(np.diff(E) <= 1e-9 * np.abs(E).max()) and E[-1] < E[0]
        errs[N] = np.abs(r.h - ref.h).max()
    assert errs[64] < 2e-9 and errs[48] < 0.5 * errs[32] and errs[64] < 0.2 * errs[48]


def test_grading_at_the_clamp_is_what_makes_elements_converge(nh10, lobatto_reference, monkeypatch):
    """The corner of the clamped section and the free surface is singular: on equal elements the
    error decays only algebraically and is 400x larger at N = 64 (measured 1.5e-7 against 3.7e-10)."""
    graded = nh10.evolve(N=64, basis="elements", N_max=64, **_PAPER_KW)
    monkeypatch.setattr(se, "CLAMP_LAYERS", 0)
    equal = nh10.evolve(N=64, basis="elements", N_max=64, **_PAPER_KW)
    e_g = np.abs(graded.h - lobatto_reference.h).max()
    e_u = np.abs(equal.h - lobatto_reference.h).max()
    assert e_u > 50 * e_g


def test_elements_run_resumes_bit_for_bit(nh10, tmp_path):
    kw = dict(_PAPER_KW, N=32, basis="elements", N_max=32, t_end=2.0)
    full = nh10.evolve(**kw)
    part = nh10.evolve(output=tmp_path / "el.h5", max_steps=17, **kw)
    assert part.status == "max_steps"
    res = nh10.evolve(output=tmp_path / "el.h5", restart=tmp_path / "el.h5", **kw)
    assert np.array_equal(res.r_max, full.r_max) and np.array_equal(res.h, full.h)
    assert ce.read_result(tmp_path / "el.h5").params["basis"] == "elements"


def test_elements_refine_locally_and_resume_through_a_refinement(nh10, tmp_path):
    """With a space_tol the element run halves the elements whose own tail is too large (the map is
    kept); the tail ends within space_tol, the invariants hold through the transfers, and a run
    stopped after a refinement resumes bit for bit (the element ends are in the checkpoint)."""
    kw = dict(_PAPER_KW, N=16, basis="elements", space_tol=1e-6, dt=None, t_end=10.0)
    r = nh10.evolve(**kw)
    assert r.remaps and r.status == "t_end"
    rec = r.remaps[0]
    assert rec["map_kept"] and 0 < rec["split"] < rec["from"][1] // 8  # local: not every element
    # the same transient on the global Lobatto basis (an independent discretisation), to rtol
    ref = nh10.evolve(**dict(kw, basis="lobatto", N=48, space_tol=1e3))
    assert np.abs(r.h - ref.h).max() < 1e-5
    assert np.abs(r.snapshot_h[:, -1] - 1.0).max() < 1e-14
    assert np.abs(r.volume - 20.0).max() < 1e-10 * 20.0
    E = r.energy
    assert np.all(np.diff(E) <= 1e-9 * np.abs(E).max())
    part = nh10.evolve(output=tmp_path / "ref.h5", max_steps=rec["step"] + 10, **kw)
    assert part.remaps and part.stats["final_grid"] == rec["to"]
    res = nh10.evolve(output=tmp_path / "ref.h5", restart=tmp_path / "ref.h5", **kw)
    assert np.array_equal(res.r_max, r.r_max) and np.array_equal(res.h, r.h)
    with pytest.raises(ce.CheckpointError, match="element ends"):
        nh10.evolve(output=tmp_path / "ref.h5", restart=tmp_path / "ref.h5", **dict(kw, basis="lobatto"))


@pytest.mark.parametrize("kw,match", [(dict(N=36), "multiple of 8"), (dict(N=32, N_max=100), "N_max=100"),
                                      (dict(N=36, symmetric=False, boundary="periodic"), "multiple of 8")])
def test_elements_bad_input(nh10, kw, match):
    with pytest.raises(ValueError, match=match):
        nh10.evolve(**{**_PAPER_KW, "basis": "elements", **kw})


def test_pressure_rows_have_the_scale_of_their_element():
    """Each element mode's row weight is its mass, int_e P_m^2 ds / pi, from the grid's quadrature
    (independent of the formula in pressure_row_scale)."""
    g = ElementGrid(96, "clamp")
    Np = g.pressure_count(2)
    Cp = g.pressure_values(Np).toarray()
    mass = (g.weights[:, None] * Cp**2).sum(axis=0) / np.pi
    assert np.allclose(g.pressure_row_scale(Np), mass, rtol=1e-13)


def test_pressure_transfer_reads_each_element_on_small_elements(nh10):
    """A discontinuous pressure sampled element by element: on elements far below the float
    spacing of a shifted coordinate (the clamp layers halved three times, h = 3e-5), the transfer
    of a state to its own grid returns it (a point on an element end read from the neighbour gave
    an error of 1e-2 in p)."""
    from capelastic.models.axisymmetric_fields import transfer

    e = ElementGrid(1696, "clamp").edges
    for _ in range(3):
        flags = np.zeros(len(e) - 1, dtype=bool)
        flags[-3:] = True
        e = ElementGrid(8 * (len(e) - 1), "clamp", edges=e).split(flags)
    c = AxisymmetricCell(nh10, AxialMap.uniform(200.0), 6, 8 * (len(e) - 1), ends="clamp", basis="elements", edges=e)
    assert c.grid.h.min() < 5e-5
    x = _perturbed(c, np.random.default_rng(3), 1e-3)
    x2 = transfer(c, x, c)
    sl = c.field_slices()
    assert np.abs(x2[sl["p"]] - x[sl["p"]]).max() < 1e-10  # measured 7e-12
    assert np.abs(x2[sl["b"]] - x[sl["b"]]).max() < 1e-12


def test_mergeable_pairs_and_split_with_merges():
    g = ElementGrid(64, "mirror")  # 8 equal elements
    small = np.array([1, 1, 1, 0, 1, 1, 1, 1], dtype=bool)
    assert list(g.mergeable(small)) == [0, 4, 6]  # disjoint, from the left; 2 has no small partner
    flags = np.zeros(8, dtype=bool)
    flags[3] = True
    e = g.split(flags, merge=[0, 4])
    assert len(e) == 9 + 1 - 2 and np.isclose(e[1], 2 * g.h[0]) and np.any(np.isclose(e, g.edges[3] + g.h[3] / 2))
    with pytest.raises(ValueError, match="halved and merged"):
        g.split(flags, merge=[2])
    graded = ElementGrid(96, "clamp")
    assert all(i < 8 for i in graded.mergeable(np.ones(graded.K, dtype=bool)))  # layers differ in size


def test_a_refinement_merges_the_over_resolved_elements(nh10):
    """An event that halves the element with the largest tail also merges the neighbours whose
    tails are far below space_tol; the state keeps its volume and shape, the tail ends within
    0.5 space_tol."""
    from capelastic.models.axisymmetric_fields import element_tails
    from capelastic.solvers.axisymmetric.dynamics import Run, _refine_elements

    run = Run(nh10, 1.0, AxialMap.uniform(40.0), 6, 256, "mirror", "elements")
    # a bump at z = 0 (a Gaussian sum of cosines): large tails there, tiny ones far from it
    m = np.arange(1, 41)
    y = run.project(run.dyn.perturbed_state(0.2, np.exp(-(m / 8.0) ** 2) / np.exp(-(m / 8.0) ** 2).sum()))
    et = element_tails(run.cell, run.dyn.x_of(y))
    assert et.max() > 1e4 * et.min()
    tol = 0.5 * et.max()
    remaps = []
    new, ynew = _refine_elements(run, y, tol, 4096, 0.0, 0, remaps)
    rec = remaps[0]
    assert rec["split"] >= 1 and rec["merged"] >= 1 and rec["to"][1] < rec["from"][1]
    assert rec["tails_after"]["axial"] <= 0.5 * tol
    assert new.dyn.diagnostics(ynew)[0] == pytest.approx(40.0, rel=1e-12)
    s = np.linspace(0.0, np.pi, 501)
    assert np.abs(new.dyn.surface_radius(ynew, s) - run.dyn.surface_radius(y, s)).max() < 1e-10  # measured 5e-12


# --------------------------------------------------------------------------- the whole period on elements
_WHOLE_KW = dict(Oh=1.0, length=14.0, n=6, basis="elements", symmetric=False, steady_tol=0.0)


def test_whole_period_elements_symmetric_start_equals_the_half_cell(nh10):
    """A mirror-symmetric start on periodic elements (no symmetry imposed) stays symmetric to
    rounding and follows the half cell on elements (symmetry imposed, the same elements on [0, pi])
    to 1e-12."""
    kw = dict(_WHOLE_KW, amplitude=0.1, mode=1, t_end=3.0, dt=0.05, space_tol=1e3)
    full = nh10.evolve(N=32, **kw)
    half = nh10.evolve(N=16, **dict(kw, symmetric=True))
    assert full.params["basis"] == "elements" and full.params["symmetric"] is False
    assert full.z_out[-1] == pytest.approx(14.0)
    assert abs(full.final_r_min - half.final_r_min) < 1e-12 and abs(full.final_r_max - half.final_r_max) < 1e-12
    assert np.abs(full.h - full.h[::-1]).max() < 1e-12
    assert np.abs(full.volume - 14.0).max() < 1e-12 * 14.0


def test_whole_period_elements_agree_with_the_fourier_period(nh10):
    """A random start with random phases, the same fixed steps (Newton converged) on two
    independent whole-period bases: periodic elements at space_tol 1e-6 and the full-period
    Fourier grid resolved to 1e-9 (no map rebuild).  The surfaces agree to 2.2e-11 (measured).
    No grid event in either: every transfer restarts the BDF2 history with one BDF1 step, whose
    O(dt^2) error at this fixed dt is 1.2e-5 (the Fourier run at space_tol 1e-6 rebuilds its map
    once: 1.2e-5 off, 3.2e-6 at dt = 0.05)."""
    kw = dict(_WHOLE_KW, amplitude=0.2, mode=None, seed=4, t_end=5.0, dt=0.1, N=24, newton_tol=1e-6)
    el = nh10.evolve(space_tol=1e-6, **kw)
    fo = nh10.evolve(**dict(kw, basis="fourier", space_tol=1e-9))
    assert not fo.remaps and not el.remaps
    assert np.abs(el.h - fo.h).max() < 1e-9
    assert np.abs(el.h - el.h[::-1]).max() > 1e-2  # not mirror-symmetric


def test_whole_period_elements_conserve_momentum_and_resume_through_a_refinement(nh10, momentum_log, tmp_path):
    """The bead forms where the random start puts it; elements are halved there (the map kept
    uniform), the axial momentum stays zero to rounding at every step through the transfer (a
    nested split; a merge, where the momentum correction acts, is the next test), the
    volume is L, the energy decays, and a run stopped after the refinement resumes bit for bit."""
    kw = dict(_WHOLE_KW, amplitude=0.1, mode=None, seed=4, t_end=80.0, space_tol=1e-5, rtol=1e-3, N=24)
    r = nh10.evolve(output=tmp_path / "w.h5", **kw)
    mom = list(momentum_log)
    assert r.status == "t_end" and r.remaps
    rec = r.remaps[0]
    assert 0 < rec["split"] < rec["from"][1] // 8  # local: not every element
    assert len(mom) > 50 and np.abs(mom).max() < 1e-12
    assert np.abs(r.volume - 14.0).max() < 1e-12 * 14.0
    E = r.energy
    assert np.all(np.diff(E) <= 1e-9 * np.abs(E).max()) and E[-1] < E[0]
    assert abs(r.h[0] - r.h[-1]) < 1e-10  # z = 0 and z = L: the same point of the thread
    assert r.final_r_min < 0.7  # the thread has formed (from 1 +- 0.1)
    part = nh10.evolve(output=tmp_path / "p.h5", max_steps=rec["step"] + 3, **kw)
    assert part.remaps and part.stats["final_grid"] == rec["to"]
    res = nh10.evolve(output=tmp_path / "p.h5", restart=tmp_path / "p.h5", **kw)
    assert np.array_equal(res.r_max, r.r_max) and np.array_equal(res.h, r.h)
    assert ce.read_result(tmp_path / "p.h5").params["symmetric"] is False


def test_whole_period_transfer_to_merged_elements_keeps_the_momentum(nh10):
    """A merge is not nested: interpolating v onto the coarser elements changes the axial momentum
    (by 1.7e-2 at this state, found by review), and the transfer restores it with a uniform axial
    velocity; a nested split keeps it by itself.  Volume and the constraint hold after both."""
    from capelastic.solvers.axisymmetric.dynamics import Run, _initial_state

    run = Run(nh10, 1.0, AxialMap.uniform(14.0), 6, 64, "none", "elements")
    g = run.cell.grid
    y = _initial_state(run, 0.2, np.array([1.0, 0.5]), np.array([0.3, 1.1]))
    y[run.dyn.sv] = 1e-2 * np.random.default_rng(0).standard_normal(run.dyn.nu)
    y = run.project(y)
    P0 = run.dyn.axial_momentum(y)
    assert abs(P0) > 1e-3  # a state with momentum: what is kept is not a zero
    split = np.zeros(g.K, dtype=bool)
    split[[0, g.K - 1]] = True  # both elements at the seam
    for flags, merge in ((split, None), (np.zeros(g.K, dtype=bool), np.array([2, 5]))):
        K = g.K + int(flags.sum()) - (0 if merge is None else len(merge))
        new = Run(nh10, 1.0, run.cell.map, 6, 8 * K, "none", "elements", edges=g.split(flags, merge))
        ynew = run.transfer_to(new, y)
        assert abs(new.dyn.axial_momentum(ynew) - P0) < 1e-13 * abs(P0)
        assert new.dyn.diagnostics(ynew)[0] == pytest.approx(14.0, rel=1e-12)
        assert np.abs(new.cell.constraint_rows(new.dyn.x_of(ynew))).max() < 1e-11


def test_whole_period_elements_follow_a_random_start_to_the_periodic_state_at_alpha_50():
    """alpha = 50, one fastest wavelength, a random 1 % start with random phases, no symmetry: the
    bead forms where the start puts it, the elements are refined there (the map stays uniform),
    and the rest state is the periodic state within the run's own error estimate (measured: 1.6e-8
    in r_min, r_max and 2.2e-6 over the profile, estimate 1.3e-5, N = 184, in 27 s; the whole-period
    Fourier maps reach only t = 95 in 317 s, at N = 240, on
    this start, docs/axisymmetric-dynamics.md)."""
    m = ce.AxisymmetricModel(ce.NeoHookean(), 50.0)
    L = 2 * np.pi / m.fastest_mode(1.0).q
    ref = m.periodic_state(L)
    r = m.evolve(Oh=1.0, length=L, symmetric=False, basis="elements", n=8, N=32, amplitude=0.01, mode=None, seed=1,
                 steady_tol=1e-6, rtol=1e-3, space_tol=1e-4, N_max=1024)
    assert r.status == "steady" and r.remaps and r.stats["final_grid"][1] > 32  # refined as the bead formed
    err = max(abs(r.final_r_min - ref.r_min), abs(r.final_r_max - ref.r_max))
    assert err < r.error_estimate
    assert np.abs(r.volume - L).max() < 1e-10 * L
    # the whole profile, not only its extrema (a flat thread's minimum can be lucky): the reference
    # translated to the bead by least squares, at the 129 output points (measured 2.2e-6)
    from scipy.optimize import minimize_scalar

    def misfit(c):
        zz = np.mod(r.z_out - c, L)
        return r.h - ref.h(np.where(zz > L / 2, L - zz, zz))

    cs = np.linspace(0.0, L, 257)  # spacing L/256, well inside the bead's width; refined below
    c0 = cs[int(np.argmin([np.sum(misfit(c) ** 2) for c in cs]))]
    c = minimize_scalar(lambda c: float(np.sum(misfit(c) ** 2)), bounds=(c0 - cs[1], c0 + cs[1]), method="bounded",
                        options={"xatol": 1e-12}).x
    assert np.abs(misfit(c)).max() < r.error_estimate
