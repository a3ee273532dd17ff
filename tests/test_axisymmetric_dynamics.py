"""Full axisymmetric dynamics: the semi-discrete identities, the linear growth rate, the relaxation to
the periodic equilibrium, the invariants, restarts and bad input.

References are independent of the time stepper: the growth rate of the collocation eigenproblem
(`m.growth_rate`), the Newton equilibrium (`m.periodic_state`), exact identities of the
semi-discrete Lagrangian (power of the inertia and viscous forces), finite differences.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import capelastic as ce
from capelastic.models.axisymmetric_cell import AxisymmetricCell
from capelastic.models.axisymmetric_dynamics import AxisymmetricDynamics
from capelastic.models.axisymmetric_grid import AxialMap

EPS = np.finfo(float).eps


@pytest.fixture(scope="module")
def nh10():
    return ce.AxisymmetricModel(ce.NeoHookean(), 10.0)


def _random_state(dyn, rng, amp=0.1):
    y = dyn.perturbed_state(amp, [1.0, 0.3])
    y[dyn.su] += 1e-3 * rng.standard_normal(dyn.nu)
    y[dyn.sv] = 1e-2 * rng.standard_normal(dyn.nu)
    y[dyn.sa] = 1e-2 * rng.standard_normal(dyn.nu)
    return y


@pytest.fixture(scope="module")
def small(nh10):
    cell = AxisymmetricCell(nh10, AxialMap.uniform(20.0), 6, 20)
    return AxisymmetricDynamics(cell, 0.7)


@pytest.fixture(scope="module", params=["mirror", "clamp", "none", "mirror-elements", "clamp-elements"])
def both_ends(request, nh10):
    """The periodic half cell (Fourier), the clamped one of the paper's domain (Lobatto), the full
    period without mirror planes (full Fourier), and both half cells on spectral elements (sparse
    matrices; 4 elements, the clamped one graded)."""
    ends, _, basis = request.param.partition("-")
    N = 32 if basis else (14 if ends == "none" else 20)
    cell = AxisymmetricCell(nh10, AxialMap.uniform(20.0), 6, N, ends=ends, basis=basis or None)
    return AxisymmetricDynamics(cell, 0.7)


# --------------------------------------------------------------------------- semi-discrete identities
def test_newton_matrix_is_the_derivative_of_the_momentum_rows(both_ends):
    """Finite differences of the momentum rows in u, v, a against the assembled blocks, and the
    one-pass reduced matrix against the blocks."""
    dyn = both_ends
    rng = np.random.default_rng(1)
    y = _random_state(dyn, rng)
    Ku, Kv, M, mp, gu = dyn.jacobian_blocks(y)
    for sl, K in ((dyn.su, Ku), (dyn.sv, Kv), (dyn.sa, M)):
        d = rng.standard_normal(dyn.nu)
        e = 1e-6
        yp, ym = y.copy(), y.copy()
        yp[sl] += e * d
        ym[sl] -= e * d
        fd = (dyn.momentum(yp)[0] - dyn.momentum(ym)[0]) / (2 * e)
        assert np.abs(fd - K @ d).max() < 1e-7 * np.abs(fd).max()
    c = 7.3
    A, apply = dyn.newton_matrix(y, c)
    A = A.toarray() if hasattr(A, "toarray") else A  # sparse on spectral elements
    nu = dyn.nu
    assert np.abs(A[:nu, :nu] - (Ku + c * Kv + c * c * M)).max() < 1e-13 * np.abs(A).max()
    assert np.array_equal(A[:nu, nu:], mp) and np.array_equal(A[nu:, :nu], gu)
    ru, rv = rng.standard_normal(nu), rng.standard_normal(nu)
    assert np.abs(apply(ru, rv) - (Kv @ ru + M @ (c * ru + rv))).max() < 1e-12 * np.abs(apply(ru, rv)).max()


def test_power_of_inertia_and_viscous_forces(both_ends):
    """v . (Lagrange terms of T) = dT/dt along (u + t v, v + t a), and v . (viscous force) = 2 R
    (the dissipation rate): the identities behind the discrete energy law."""
    dyn = both_ends
    rep = 2 * np.pi / dyn.cell.grid.span  # copies of the computed interval per period
    rng = np.random.default_rng(2)
    y = _random_state(dyn, rng)
    u, v, a, _ = dyn.split(y)

    def T(uu, vv):
        yy = y.copy()
        yy[dyn.su], yy[dyn.sv] = uu, vv
        return dyn.diagnostics(yy)[2] * dyn.alpha / (2 * rep)  # back to the computed interval, mu h0^3

    e = 1e-5
    dT = (T(u + e * v, v + e * a) - T(u - e * v, v - e * a)) / (2 * e)
    assert v @ dyn.inertia(u, v, a) == pytest.approx(dT, rel=1e-8)
    diss_half = dyn.diagnostics(y)[3] * dyn.alpha / (2 * rep)
    assert v @ dyn.viscous(u, v) == pytest.approx(diss_half, rel=1e-12)


def test_perturbed_state_is_exactly_incompressible(small):
    dyn = small
    y = dyn.perturbed_state(0.2, [1.0, -0.5, 0.25])
    con = dyn.momentum(y)[1]
    assert np.abs(con).max() < 1e-14
    assert dyn.diagnostics(y)[0] == pytest.approx(20.0, rel=1e-14)  # volume per period = L
    class Bump:  # a non-uniform (but valid) map: the exact construction does not hold there
        L = 20.0

        def __call__(self, z):
            z = np.asarray(z, dtype=float)
            k = 2 * np.pi / self.L
            return 1 + 0.2 * np.cos(k * z), -0.2 * k * np.sin(k * z), -0.2 * k * k * np.cos(k * z)

    other = AxisymmetricDynamics(AxisymmetricCell(dyn.cell.model, AxialMap.from_shape(Bump()), 6, 20), 0.7)
    with pytest.raises(ValueError, match="uniform map"):
        other.perturbed_state(0.2, [1.0])


# --------------------------------------------------------------------------- linear regime
def _measured_rate(run, t_from):
    sel = run.t >= t_from
    amp = np.log(run.r_max[sel] - run.r_min[sel])
    return np.polyfit(run.t[sel], amp, 1)[0]


def test_linear_growth_rate_matches_the_eigenproblem(nh10):
    """A 1e-6 single mode grows at the full model's growth rate (collocation eigenproblem), not the
    slender one (which differs by 1.5e-3 here)."""
    q, Oh = 0.3, 1.0
    run = nh10.evolve(Oh=Oh, length=2 * math.pi / q, n=6, N=16, amplitude=1e-6, mode=1, t_end=60.0, rtol=1e-7,
                      atol=1e-12, steady_tol=0.0)
    rate = _measured_rate(run, 40.0)
    exact = nh10.growth_rate(q, Oh)
    assert rate == pytest.approx(exact, rel=1e-3)
    slender = ce.SlenderModel(ce.NeoHookean(), 10.0).growth_rate(q, Oh)
    assert abs(rate - exact) < 0.2 * abs(slender - exact)
    assert np.abs(run.volume - run.volume[0]).max() < 1e-10 * run.volume[0]


@pytest.mark.slow
@pytest.mark.parametrize("alpha", [10.0, 50.0])
@pytest.mark.parametrize("Oh", [0.1, 1.0, 10.0])
def test_linear_growth_rate_band(alpha, Oh):
    m = ce.AxisymmetricModel(ce.NeoHookean(), alpha)
    qm = float(m.cutoff())  # the marginal wavenumber (static: independent of Oh)
    for frac in (0.25, 0.5, 0.75):
        q = frac * qm
        exact = m.growth_rate(q, Oh)
        t_end = min(12.0 / exact, 400.0)
        run = m.evolve(Oh=Oh, length=2 * math.pi / q, n=8, N=16, amplitude=1e-7, mode=1, t_end=t_end, rtol=1e-8,
                       atol=1e-13, steady_tol=0.0)
        assert _measured_rate(run, 0.6 * t_end) == pytest.approx(exact, rel=1e-3)


# --------------------------------------------------------------------------- nonlinear
def test_periodic_cell_relaxes_to_the_periodic_equilibrium(nh10):
    """From a 1 % mode-1 perturbation one wavelength ends at m.periodic_state(L) within the run's
    own error estimate, with the grid rebuilt on the forming thread (no a-priori map); energy never
    increases, the volume stays L."""
    L = 24.843762769215  # the full model's fastest wavelength at Oh = 1
    ref = nh10.periodic_state(L)
    run = nh10.evolve(Oh=1.0, length=L, n=8, N=32, amplitude=0.01, mode=1, steady_tol=1e-6, rtol=1e-5,
                      space_tol=1e-5)
    assert run.status == "steady"
    assert run.remaps, "the map must follow the thread"
    err = max(abs(run.final_r_min - ref.r_min), abs(run.final_r_max - ref.r_max))
    assert err < max(run.error_estimate, 1e-6)
    assert err < 1e-5
    E = run.energy
    assert np.all(np.diff(E) <= 1e-9 * np.abs(E).max())
    assert np.abs(run.volume - L).max() < 1e-10 * L


def test_time_order_is_two(nh10):
    """Fixed steps dt, dt/2, dt/4 on a nonlinear transient (fixed grid, no rebuild): the final
    radii converge at BDF2's order."""
    kw = dict(Oh=1.0, length=14.0, n=6, N=16, amplitude=0.2, mode=1, t_end=4.0, space_tol=1.0, steady_tol=0.0)
    r = [nh10.evolve(dt=dt, **kw) for dt in (0.2, 0.1, 0.05, 0.025)]
    assert all(x.status == "t_end" and x.t[-1] == pytest.approx(4.0, abs=1e-12) for x in r)
    rm = np.array([x.final_r_max for x in r])
    d = np.abs(np.diff(rm))
    orders = np.log2(d[:-1] / d[1:])
    assert np.all((orders > 1.8) & (orders < 2.3)), orders


def test_gent_runs_and_keeps_the_invariants():
    m = ce.AxisymmetricModel(ce.Gent(Jm=10.0), 20.0)
    run = m.evolve(Oh=1.0, length=16.0, n=6, N=16, amplitude=0.05, mode=1, t_end=30.0)
    E = run.energy
    assert np.all(np.diff(E) <= 1e-10 * np.abs(E).max())
    assert np.abs(run.volume - 16.0).max() < 1e-10 * 16.0
    assert run.r_max[-1] > run.r_max[0]  # the mode grows (alpha = 20 is above the onset)


# --------------------------------------------------------------------------- files and restarts
# amplitude 0.25: resolved to space_tol on the starting grid (N = 16), so that the run rebuilds its map
# later (at step 10: 16 -> 24) rather than starting on a finer one
_RESTART_KW = dict(Oh=1.0, length=14.0, n=6, N=16, amplitude=0.25, mode=1, t_end=6.0, space_tol=1e-9,
                   remap_every=5, checkpoint_every=15)


def test_restart_reproduces_the_uninterrupted_run(nh10, tmp_path):
    """Stopped by max_steps between remaps and resumed from the file: bit-identical to one run,
    through map rebuilds."""
    full = nh10.evolve(output=tmp_path / "full.h5", **_RESTART_KW)
    assert full.remaps
    part = nh10.evolve(output=tmp_path / "part.h5", max_steps=23, **_RESTART_KW)
    assert part.status == "max_steps"
    res = nh10.evolve(output=tmp_path / "part.h5", restart=tmp_path / "part.h5", **_RESTART_KW)
    for k in ("t", "r_min", "r_max", "free_energy", "kinetic", "volume"):
        assert np.array_equal(getattr(res, k), getattr(full, k)), k
    assert np.array_equal(res.h, full.h)
    from capelastic.results._hdf5 import seal_state

    assert seal_state(tmp_path / "part.h5") == "sealed"  # the resumed run's file, sealed at its close
    back = ce.read_result(tmp_path / "part.h5")
    assert isinstance(back, ce.AxisymmetricEvolution)
    assert np.array_equal(back.t, full.t) and np.array_equal(back.snapshot_h[-1], full.snapshot_h[-1])
    assert set(full.snapshot_t) <= set(back.snapshot_t)  # plus the snapshot at the interruption
    assert back.error_estimate == full.error_estimate and back.tolerance == full.tolerance
    assert len(back.remaps) == len(full.remaps)


def test_a_failed_run_is_recorded_readable_and_resumable(nh10, tmp_path, fail_step):
    """A step that fails ends the run with a ConvergenceError, and the file records the run up to
    its last accepted step with status "failed" and the error's message: it reads back as a result
    that says so (the same final state as a run stopped there by max_steps), and it resumes from
    that state bit for bit to the uninterrupted run's end."""
    full = nh10.evolve(output=tmp_path / "full.h5", **_RESTART_KW)
    path = tmp_path / "failed.h5"
    restore = fail_step("advance", 6)
    with pytest.raises(ce.ConvergenceError, match="step size underflow") as exc:
        nh10.evolve(output=path, **_RESTART_KW)
    restore()
    assert exc.value.diagnostics["output"] == str(path.resolve())
    assert any("status 'failed'" in n for n in exc.value.__notes__)
    back = ce.read_result(path)
    assert back.status == "failed" and back.stats["failure"] == str(exc.value)
    steps = back.stats["accepted"]
    assert 0 < steps < full.stats["accepted"] and back.t[-1] == exc.value.diagnostics["t"] > 0
    assert back.snapshot_t[-1] == back.t[-1] and np.isfinite(back.error_estimate)
    assert "J_defect" in back.stats and back.stats["final_grid"] == exc.value.diagnostics["grid"]
    there = nh10.evolve(output=tmp_path / "there.h5", max_steps=steps, **_RESTART_KW)
    assert np.array_equal(back.h, there.h) and np.array_equal(back.t, there.t)
    res = nh10.evolve(output=path, restart=path, **_RESTART_KW)
    assert res.status == full.status and np.array_equal(res.t, full.t) and np.array_equal(res.h, full.h)
    assert ce.read_result(path).status == full.status and "failure" not in res.stats


def test_a_resumed_run_killed_midway_does_not_read_as_the_previous_end(nh10, tmp_path, interrupt_step):
    """A file reopened to resume drops the previous call's end (status, stats, error estimate):
    a resumed run interrupted before its end reads as interrupted, never as the earlier stop with
    the newer rows after it."""
    path = tmp_path / "part.h5"
    nh10.evolve(output=path, max_steps=8, **_RESTART_KW)
    assert ce.read_result(path).status == "max_steps"
    interrupt_step("advance", 4)  # a kill after some steps (the file is closed, not sealed final)
    with pytest.raises(KeyboardInterrupt):
        nh10.evolve(output=path, restart=path, **_RESTART_KW)
    with pytest.raises(ce.CheckpointError, match="interrupted"):
        ce.read_result(path)


@pytest.mark.slow
def test_killed_run_resumes_exactly(nh10, tmp_path):
    """SIGKILL at the third checkpoint: the resumed run is bit-identical."""
    import os
    import signal
    import subprocess
    import sys
    import textwrap

    if not hasattr(signal, "SIGKILL"):
        pytest.skip("needs SIGKILL")
    path = tmp_path / "killed.h5"
    code = textwrap.dedent(f"""
        import os, signal
        import capelastic as ce
        from capelastic.solvers.axisymmetric import dynamics as D
        orig, calls = D._write_checkpoint, [0]
        def wrapped(*a, **k):
            calls[0] += 1
            if calls[0] == 3:
                os.kill(os.getpid(), signal.SIGKILL)
            return orig(*a, **k)
        D._write_checkpoint = wrapped
        ce.AxisymmetricModel(ce.NeoHookean(), 10.0).evolve(output={str(path)!r}, **{_RESTART_KW!r})
    """)
    p = subprocess.run([sys.executable, "-c", code], env=dict(os.environ), capture_output=True)
    assert p.returncode == -signal.SIGKILL, p.stderr.decode()[-2000:]
    res = nh10.evolve(output=path, restart=path, **_RESTART_KW)
    full = nh10.evolve(output=tmp_path / "full.h5", **_RESTART_KW)
    assert np.array_equal(res.t, full.t) and np.array_equal(res.energy, full.energy)
    assert np.array_equal(res.h, full.h)


def test_restart_refuses_a_different_run(nh10, tmp_path):
    path = tmp_path / "a.h5"
    nh10.evolve(output=path, max_steps=5, **_RESTART_KW)
    kw = dict(_RESTART_KW, Oh=2.0)
    with pytest.raises(ce.CheckpointError, match="Oh"):
        nh10.evolve(output=path, restart=path, **kw)


# --------------------------------------------------------------------------- bad input
@pytest.mark.parametrize("kw,match", [
    (dict(boundary="free"), "boundary"),
    (dict(n=3), "n=3"),
    (dict(N=8), "N=8"),
    (dict(amplitude=1.0), "amplitude"),
    (dict(length=-1.0), "length"),
    (dict(Oh=-1.0), "Oh"),
    (dict(mode=0), "mode"),
    (dict(rtol=0.0), "rtol"),
    (dict(space_tol=float("nan")), "space_tol"),
    (dict(t_end=np.inf, steady_tol=0.0), "steady_tol"),
    (dict(n_r=8), "n=6 and n_r=8"),
    (dict(n_z=24), "N=16 and n_z=24"),
    (dict(n_max=4), r"n_max=4 \(largest radial nodes\) is outside the admissible range: an integer 6 <= n_max <= 40"),
    (dict(n_max=8, J_tol=0.0), "J_tol"),
])
def test_bad_input(nh10, kw, match):
    base = dict(Oh=1.0, length=10.0, n=6, N=16, t_end=1.0)
    base.update(kw)
    with pytest.raises(ValueError, match=match):
        nh10.evolve(**base)


def test_a_step_that_cannot_converge_is_an_error_naming_the_tails(nh10, tmp_path):
    """A fixed step far too large for the nonlinear start: the Newton iteration fails and the run
    stops with a ConvergenceError that says so and names both spectral tails (the radial one is
    not adapted: n is the user's), never a returned state."""
    with pytest.raises(ce.ConvergenceError, match=r"fixed step dt=50.*axial tail .* space_tol=1e-06; radial tail "
                                                  r".* at n=6, which is not adapted") as exc:
        nh10.evolve(Oh=1.0, length=16.0, n=6, N=16, amplitude=0.5, mode=1, dt=50.0, t_end=400.0, steady_tol=0.0,
                    output=tmp_path / "failed.h5")
    back = ce.read_result(tmp_path / "failed.h5")  # the file records the run to its last accepted state: the start
    assert back.status == "failed" and back.t[-1] == 0.0 and back.stats["failure"] == str(exc.value)
    assert exc.value.diagnostics["grid"][0] == 6 and set(exc.value.diagnostics["tails"]) == {"axial", "radial"}
    jd = exc.value.diagnostics["J_defect"]
    assert "|J - 1| between the collocation points" in str(exc.value) and 0 < jd["max"] and 0 < jd["R"] < 1


@pytest.mark.parametrize("basis", ["fourier", "elements"])
def test_the_step_projection_restores_J_with_a_stale_matrix(nh10, basis):
    """After each step the controller restores the constraint rows with the factored Newton matrix;
    that matrix may be many steps old and contract slowly (with newton_tol 3e-2 on the Fig. 1
    domain it stopped near 1e-9, and the volume strayed by 2.7e-9).  With a matrix factored at the
    cylinder and a state far from it, the projection still ends at the rows' rounding floor: the
    exact projection takes over."""
    from capelastic.solvers.axisymmetric.dynamics import Run

    ends = "clamp" if basis == "elements" else "mirror"
    run = Run(nh10, 1.0, AxialMap.uniform(20.0), 6, 32, ends, basis)
    d = run.dyn
    rhs, factor, solve, diag, project = run.callbacks()
    y_cyl = np.zeros(d.n)
    y_cyl[d.su], y_cyl[d.sp] = np.split(run.cell.uniform_state(), [d.nu])
    assert factor(y_cyl, np.array([1.0]), None, None) == 1  # a matrix of the cylinder, c = 1
    y = run.project(d.perturbed_state(0.6, [1.0, 0.4]))
    rng = np.random.default_rng(2)
    y[d.su] += 2e-3 * rng.standard_normal(d.nu)  # J off by ~1e-2 far from the cylinder
    assert np.max(np.abs(d.constraint(y))) > 1e-4
    assert project(y, y.copy(), None, None) == 1
    assert np.max(np.abs(d.constraint(y))) < 1e-12
    # the volume identity then holds: the volume per period (units pi h0^3) is the period's L
    out = np.zeros(7)
    diag(y, out, None, None)
    assert abs(out[0] - 20.0) < 1e-11


@pytest.mark.parametrize("basis", ["elements", "fourier"])
def test_a_stall_at_the_rounding_floor_after_a_fast_contraction_is_accepted(nh10, basis, monkeypatch):
    """The step's projection with a matrix factored near the state contracts fast and then stalls
    at the rows' rounding floor: on spectral elements that ends the projection, without the exact
    projection (which ended within 3x of the same floor on the Fig. 1 runs and cost 0.3-1.1 s a
    step at N > 700).  CONSTRAINT_TOL = 0 makes every iteration end in a stall.  The global bases
    keep the plain rule: the exact projection follows."""
    from capelastic.solvers.axisymmetric import dynamics as dy

    monkeypatch.setattr(dy, "CONSTRAINT_TOL", 0.0)
    ends = "clamp" if basis == "elements" else "mirror"
    run = dy.Run(nh10, 1.0, AxialMap.uniform(20.0), 6, 32, ends, basis)
    d = run.dyn
    rhs, factor, solve, diag, project = run.callbacks()
    y = run.project(d.perturbed_state(0.3, [1.0, 0.4]))
    assert factor(y, np.array([1.0]), None, None) == 1  # a matrix factored at the state
    rng = np.random.default_rng(3)
    y[d.su] += 1e-5 * rng.standard_normal(d.nu)
    r0 = np.max(np.abs(d.constraint(y)))
    assert r0 > 1e-7
    calls = []
    exact = run.project_positions
    monkeypatch.setattr(run, "project_positions", lambda yy, tol=1e-13: calls.append(1) or exact(yy, tol))
    assert project(y, y.copy(), None, None) == 1
    assert np.max(np.abs(d.constraint(y))) < 1e-12
    assert len(calls) == (0 if basis == "elements" else 1)


@pytest.mark.parametrize("basis", ["elements", "fourier"])
def test_the_exact_projection_keeps_its_schur_complement_while_it_contracts(nh10, basis, monkeypatch):
    """The exact projection onto J = 1 (transfers, and steps whose projection with the factored
    matrix did not reach the floor) builds G M^-1 G^T once and keeps it while each correction
    lowers the residual 10x: from a state off by 1e-3 one build instead of Newton's three, to the
    same tolerance.  The two end points differ at second order in the offset (both lie on J = 1;
    the projection is the closest point only to first order)."""
    from capelastic.solvers.axisymmetric import dynamics as dy

    ends = "clamp" if basis == "elements" else "mirror"
    run = dy.Run(nh10, 1.0, AxialMap.uniform(20.0), 6, 32, ends, basis)
    d, c = run.dyn, run.cell
    y = run.project(d.perturbed_state(0.3, [1.0, 0.4]))
    amp = 1e-3
    y[d.su] += amp * np.random.default_rng(3).standard_normal(d.nu)
    assert np.max(np.abs(d.constraint(y))) > 1e-2
    builds = []
    jac = c.constraint_jacobian
    monkeypatch.setattr(c, "constraint_jacobian", lambda x: builds.append(1) or jac(x))
    lazy = run.project_positions(y)
    n_lazy = len(builds)
    builds.clear()
    monkeypatch.setattr(dy, "SCHUR_UPDATE", 0.0)  # a new Schur complement at every iteration: Newton
    newton = run.project_positions(y)
    assert n_lazy == 1 and len(builds) == 3
    for yy in (lazy, newton):
        assert np.max(np.abs(d.constraint(yy))) <= 1e-13
    assert 0 < np.max(np.abs(lazy - newton)) < 5 * amp**2


def test_incompressibility_defect_converges_spectrally_in_n(nh10):
    """|J - 1| at the elastic points (between the pressure points, where J = 1 is imposed) is the
    discretisation error of incompressibility: rounding on the cylinder, and on the periodic
    equilibrium (alpha = 10, one fastest wavelength, N = 64 fixed) it falls by more than 10x per two
    radial nodes, to below 1e-6 at n = 8.  The final state of a run reports it."""
    from capelastic.models.axisymmetric_fields import incompressibility_defect

    cell = AxisymmetricCell(nh10, AxialMap.uniform(20.0), 6, 20)
    assert incompressibility_defect(cell, cell.uniform_state())["max"] < 1e-13
    L = 24.843762769215
    d = []
    for n in (4, 6, 8):
        st = nh10.periodic_state(L, n=n, N=64, tol=1.0, max_refinements=0)
        assert st.cell.radial.n == n and st.cell.grid.N == 64
        jd = incompressibility_defect(st.cell, st.unknowns)
        assert 0 < jd["R"] < 1 and 0 <= jd["Z"] <= L / 2
        d.append(jd["max"])
    assert d[0] > 10 * d[1] > 100 * d[2] and d[2] < 1e-6, d
    r = nh10.evolve(Oh=1.0, length=16.0, n=6, N=16, amplitude=0.01, mode=1, t_end=1.0)
    jd = r.stats["J_defect"]
    assert set(jd) == {"max", "R", "Z"} and 0 < jd["max"] < 1e-6 and 0 <= jd["Z"] <= 8.0


def test_radial_refinement_raises_n_where_it_lowers_the_J_defect(nh10, tmp_path):
    """n_max > n: where the J defect away from the clamp exceeds J_tol, n is raised by 4 -- kept
    only where that lowers the defect by 2x at least (the defect also holds the axial error, which
    more radial nodes cannot lower), a declined raise tried again only once the defect has
    doubled.  From n = 4 on the paper's domain (L = 20, alpha = 10, n_max = 12): two raises
    declined, one kept (4 -> 8), the next (8 -> 12) declined in the same event; the volume to
    rounding and the energy decay through the raise, and a run resumed from a checkpoint before
    the raise makes the same decisions, bit for bit."""
    kw = dict(Oh=1.0, length=20.0, boundary="paper", basis="elements", n=4, N=32, amplitude=0.05, mode=None, seed=1,
              space_tol=1e-5, rtol=1e-3, t_end=40.0, steady_tol=0.0, n_max=12, J_tol=1e-6, checkpoint_every=5)
    r = nh10.evolve(output=tmp_path / "full.h5", **kw)
    radial = [e for e in r.remaps if e.get("radial")]
    kept = [i for i, e in enumerate(radial) if not e.get("declined")]
    assert len(kept) == 1 and r.stats["final_grid"][0] == 8
    i = kept[0]
    k = radial[i]
    assert k["from"][0] == 4 and k["to"][0] == 8 and k["J_before"]["max"] > 1e-6
    assert k["J_after"]["max"] < k["J_before"]["max"] / 2
    tried = [e["J_before"]["max"] for e in radial[: i + 1]]
    assert i >= 1 and all(b > 2 * a for a, b in zip(tried, tried[1:])), tried  # retried at twice the defect
    for e in radial[:i]:
        assert e["declined"] and e["J_trial"]["max"] > e["J_before"]["max"] / 2 and e["trial"][0] == 8
    # the next raise, tried in the same event from the kept state, declined
    nxt = radial[i + 1]
    assert nxt["declined"] and nxt["t"] == k["t"] and nxt["from"][0] == 8 and nxt["trial"][0] == 12
    assert nxt["J_before"] == k["J_after"] and nxt["J_trial"]["max"] > nxt["J_before"]["max"] / 2
    assert np.abs(r.volume / r.volume[0] - 1).max() < 1e-12
    E = r.energy
    assert np.all(np.diff(E) <= 1e-9 * np.abs(E).max()) and E[-1] < E[0]
    assert all(e["J_before"]["Z"] <= 19.0 for e in radial)  # the clamped corner (Z = 20) left out
    for stop, n_there in ((k["step"] - 3, 4), (k["step"] + 3, 8)):  # resumed before and after the raise
        part = tmp_path / f"part{stop}.h5"
        nh10.evolve(output=part, max_steps=stop, **kw)
        assert ce.read_result(part).stats["final_grid"][0] == n_there
        res = nh10.evolve(output=part, restart=part, **kw)
        assert res.remaps == r.remaps and np.array_equal(res.h, r.h) and np.array_equal(res.t, r.t)


def test_grid_names_of_the_issue_are_the_same_parameters(nh10):
    """n_r, n_z (radial x axial points, as the paper counts them) are n, N."""
    kw = dict(Oh=1.0, length=10.0, t_end=1.0, steady_tol=0.0)
    a = nh10.evolve(n=6, N=16, **kw)
    b = nh10.evolve(n_r=6, n_z=16, **kw)
    assert np.array_equal(a.h, b.h) and a.stats["final_grid"] == b.stats["final_grid"] == [6, 16]


def test_liquid_and_existing_output_are_refused(tmp_path):
    with pytest.raises(ValueError, match="alpha"):
        ce.AxisymmetricModel(ce.NeoHookean(), math.inf).evolve(Oh=1.0, length=10.0, t_end=1.0)
    p = tmp_path / "x.h5"
    p.write_bytes(b"")
    with pytest.raises(FileExistsError):
        ce.AxisymmetricModel(ce.NeoHookean(), 10.0).evolve(Oh=1.0, length=10.0, t_end=1.0, output=p)


def test_cli_evolve_axisymmetric(tmp_path, capsys):
    import json

    from capelastic.cli import main

    out = tmp_path / "run.h5"
    argv = ["evolve", "--model", "axisymmetric", "--alpha", "10", "--Oh", "1", "--length", "14", "--n", "6", "--N",
            "16", "--mode", "1", "--amplitude", "0.05", "--t-end", "3", "-o", str(out), "--json"]
    assert main(argv) == 0
    d = json.loads(capsys.readouterr().out)
    back = ce.read_result(out)
    assert d["status"] == "t_end" and d["r_max"] == back.final_r_max and d["volume_drift"] < 1e-10
    assert main(["evolve", "--model", "axisymmetric", "--alpha", "10", "--Oh", "1", "--boundary", "paper", "--length",
                 "10", "--n", "6", "--N", "16", "--mode", "2", "--amplitude", "0.05", "--t-end", "1", "--basis", "lobatto", "-o",
                 str(tmp_path / "p.h5"), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["status"] == "t_end" and d["volume_drift"] < 1e-10
    assert ce.read_result(tmp_path / "p.h5").params["boundary"] == "paper"
    assert main(argv[:-3] + ["--full-period", "-o", str(tmp_path / "f.h5"), "--json"]) == 0
    assert ce.read_result(tmp_path / "f.h5").params["symmetric"] is False
    assert main(argv[:-3] + ["--full-period", "--basis", "elements", "-o", str(tmp_path / "e.h5"), "--json"]) == 0
    back = ce.read_result(tmp_path / "e.h5")
    assert back.params["symmetric"] is False and back.params["basis"] == "elements"
    import h5py

    assert main(argv[:-3] + ["--n-max", "10", "--J-tol", "0.05", "-o", str(tmp_path / "r.h5"), "--json"]) == 0
    with h5py.File(tmp_path / "r.h5", "r") as f:
        assert f.attrs["n_max"] == 10 and f.attrs["J_tol"] == 0.05
    capsys.readouterr()
    assert main(argv[:-3] + ["--J-tol", "0.05", "-o", str(tmp_path / "j.h5")]) == 2
    assert "--J-tol=0.05 needs --n-max" in capsys.readouterr().err


def test_damaged_evolution_files_are_refused(nh10, tmp_path):
    import h5py

    kw = dict(Oh=1.0, length=14.0, n=6, N=16, amplitude=0.05, mode=1, t_end=1.0)
    path = tmp_path / "run.h5"
    nh10.evolve(output=path, **kw)
    assert ce.read_result(path).t[-1] == pytest.approx(1.0)
    edits = {
        "times": lambda f: f["diagnostics"]["t"].__setitem__(1, -5.0),
        "missing": lambda f: f["snapshots"].__delitem__("h"),
        "shape": lambda f: f["diagnostics"]["r_min"].resize((1,)),
        "radius": lambda f: f["snapshots"]["h"].__setitem__((0, 3), -1.0),
    }
    for name, edit in edits.items():
        p = tmp_path / f"{name}.h5"
        p.write_bytes(path.read_bytes())
        with h5py.File(p, "a") as f:
            edit(f)
        with pytest.raises(ce.CheckpointError):
            ce.read_result(p)


def test_a_map_that_cannot_be_built_falls_back_then_is_a_clear_error(nh10, monkeypatch):
    """A rebuilt map whose series folds (seen with space_tol = 1e-3 at alpha = 50: a raw
    ValueError from MonotoneSeries, then Z'(s) = -77 at the nodes) is retried without the cluster
    bump; if that folds too, or folds at the nodes of the new N, the current map is kept and N
    raised; where that is not possible (N = N_max) the run stops with a ConvergenceError naming
    space_tol."""
    from capelastic.models import axisymmetric_fields as fields
    from capelastic.solvers.axisymmetric import dynamics

    real = fields.map_from_state
    calls = []

    def clustered_fails(cell, x, *, cluster=True):
        calls.append(cluster)
        if cluster:
            raise ValueError("MonotoneSeries: the series is not increasing on its interval")
        return real(cell, x, cluster=False)

    monkeypatch.setattr(dynamics, "map_from_state", clustered_fails)
    kw = dict(_RESTART_KW, checkpoint_every=100)
    run = nh10.evolve(**kw)
    assert run.remaps and all(rec["cluster"] is False for rec in run.remaps)
    assert calls.count(True) == calls.count(False) == len(run.remaps)
    assert run.error_estimate <= run.tolerance

    def folding(cell, x, *, cluster=True):
        amap = real(cell, x, cluster=cluster)
        amap.dZ = lambda s: np.cos(np.asarray(s, dtype=float))  # negative beyond s = pi/2
        return amap

    monkeypatch.setattr(dynamics, "map_from_state", folding)
    run = nh10.evolve(**kw)
    assert run.remaps and all(rec["map_kept"] and rec["cluster"] is None for rec in run.remaps)
    assert run.error_estimate <= run.tolerance and run.stats["final_grid"][1] > kw["N"]
    with pytest.raises(ce.ConvergenceError, match="no monotone axial map.*space_tol"):
        nh10.evolve(**dict(kw, N_max=kw["N"]))

    def folds_at_the_nodes(cell, x, *, cluster=True):  # positive where _map_on looks, not at the nodes
        amap = real(cell, x, cluster=cluster)

        def nodes(grid):
            raise ValueError("axial map: Z'(s) must be positive at the nodes (min -1)")

        amap.nodes = nodes
        return amap

    monkeypatch.setattr(dynamics, "map_from_state", folds_at_the_nodes)
    run = nh10.evolve(**kw)
    assert run.remaps and all(rec["map_kept"] for rec in run.remaps) and run.error_estimate <= run.tolerance
    with pytest.raises(ce.ConvergenceError, match="not usable with N"):
        nh10.evolve(**dict(kw, N_max=kw["N"]))


def test_transient_converges_geometrically_in_N(nh10):
    """Order in the axial nodes: the state at t = 25 (neck forming, r_min 0.70), fixed map and fixed
    dt (so the time error is the same in every run), against N = 56.  Spectral: the error falls
    geometrically (measured 2.4e-6, 4.5e-9, 6.4e-11, 1.5e-13 at N = 16, 24, 32, 40: a factor
    70-500 per 8 nodes), and the run's error_estimate (the axial tail) lies above it."""
    # newton_tol: with a fixed step nothing scales the Newton error to the time error, and the
    # default's (3e-2 of the error tolerance, ~3e-8 here) would lie above the spatial error of N >= 24
    kw = dict(Oh=1.0, length=14.0, n=6, amplitude=0.3, mode=1, t_end=25.0, dt=0.2, space_tol=1.0,
              steady_tol=0.0, progress=False, newton_tol=1e-6)
    ref = nh10.evolve(N=56, **kw)
    assert not ref.remaps and ref.final_r_min < 0.75
    Ns = (16, 24, 32, 40)
    errs, ests = [], []
    for N in Ns:
        r = nh10.evolve(N=N, **kw)
        errs.append(max(abs(r.final_r_min - ref.final_r_min), abs(r.final_r_max - ref.final_r_max)))
        ests.append(r.error_estimate)
    errs = np.array(errs)
    assert np.all(errs[:-1] / errs[1:] >= 20), errs
    assert errs[-1] < 1e-12, errs
    slope = np.polyfit(Ns, np.log(errs), 1)[0]
    assert slope < -0.5, (slope, errs)  # at least a factor e^0.5 per node
    assert np.all(np.array(ests) >= errs), (ests, errs)


def test_at_N_max_a_tail_within_space_tol_is_accepted(nh10, monkeypatch):
    """Found by a parameter fuzz (alpha = 180, space_tol = 2e-4): at N = N_max a rebuilt map whose
    tail is within space_tol but not within the rebuild margin (space_tol / 2) raised "tail 9.9e-5
    above space_tol = 2e-4"; within space_tol is what was asked for, so the run goes on."""
    from capelastic.solvers.axisymmetric import dynamics

    run = dynamics.Run(nh10, 1.0, AxialMap.uniform(14.0), 6, 16)
    y = run.dyn.perturbed_state(0.3, np.array([1.0]))
    tol = 1e-6

    def tails(self, y):
        return {"axial": 2 * tol if (self is run or self.N < 24) else 0.7 * tol, "radial": 0.0}

    monkeypatch.setattr(dynamics.Run, "tails", tails)
    remaps = []
    new, ynew = dynamics._adapt(run, y, tol, 24, 0.0, 0, remaps, N_min=16)
    assert ynew is not None and new.N == 24 and remaps[-1]["to"] == [6, 24]
    with pytest.raises(ce.ConvergenceError, match="above space_tol"):  # beyond space_tol at N_max: still an error
        monkeypatch.setattr(dynamics.Run, "tails", lambda self, y: {"axial": 2 * tol, "radial": 0.0})
        dynamics._adapt(run, y, tol, 24, 0.0, 0, [], N_min=16)


def test_a_transfer_that_leaves_the_domain_tries_a_finer_grid(nh10, monkeypatch):
    """Found by a parameter fuzz (Gent Jm = 10, alpha = 815): the interpolant of the state on the
    coarser grid of a rebuild overshot the locking stretch and the AdmissibilityError ended the run.
    A transfer that leaves the material's domain is now skipped (the coarser grid) or followed by a
    finer one; only at N_max is it a ConvergenceError."""
    from capelastic.solvers.axisymmetric import dynamics

    run = dynamics.Run(nh10, 1.0, AxialMap.uniform(14.0), 6, 32)
    y = run.dyn.perturbed_state(0.3, np.array([1.0]))
    tol = 1e-6
    real = dynamics.Run.transfer_to
    monkeypatch.setattr(dynamics.Run, "tails",
                        lambda self, y: {"axial": 2 * tol if self is run else 0.1 * tol, "radial": 0.0})

    def coarse_fails(self, other, y):
        if other.N < 40:
            raise ce.AdmissibilityError("deformation outside the material's domain")
        return real(self, other, y)

    monkeypatch.setattr(dynamics.Run, "transfer_to", coarse_fails)
    new, ynew = dynamics._adapt(run, y, tol, 64, 0.0, 0, [], N_min=16)
    assert new.N == 40 and np.all(np.isfinite(ynew))  # 24 (one notch fewer) and 32 skipped

    def always_fails(self, other, y):
        raise ce.AdmissibilityError("deformation outside the material's domain")

    monkeypatch.setattr(dynamics.Run, "transfer_to", always_fails)
    with pytest.raises(ce.ConvergenceError, match="cannot be transferred"):
        dynamics._adapt(run, y, tol, 64, 0.0, 0, [], N_min=16)


def test_the_unperturbed_cylinder_stays_and_is_resolved(nh10):
    """Found by a fuzz: amplitude = 0 (w is rounding noise, its relative tail O(1)) drove the map
    rebuilds to N_max and a ConvergenceError.  The cylinder is an exact discrete equilibrium: the
    run is steady at once, with no rebuild, radius 1 to rounding."""
    r = nh10.evolve(Oh=1.0, length=20.0, n=6, N=32, amplitude=0.0, t_end=50.0, progress=False)
    assert r.status == "steady" and not r.remaps and r.error_estimate <= r.tolerance
    assert abs(r.final_r_min - 1) < 1e-14 and abs(r.final_r_max - 1) < 1e-14


def test_an_initial_state_beyond_locking_names_the_amplitude():
    m = ce.AxisymmetricModel(ce.Gent(Jm=10.0), 10.151)
    with pytest.raises(ce.AdmissibilityError, match="amplitude=0.9"):
        m.evolve(Oh=50.0, length=0.5, n=8, N=18, amplitude=0.9, mode=1, t_end=1.0, progress=False)


# --------------------------------------------------------------------------- the paper's domain (clamped end)
_PAPER_KW = dict(Oh=1.0, length=10.0, boundary="paper", n=6, amplitude=0.05, mode=2, t_end=5.0, steady_tol=0.0,
                 dt=0.05, space_tol=1e3)


def test_clamped_cell_state_is_incompressible_and_clamped(nh10):
    """The initial state of the paper's domain: J = 1 (projected), p = 0 at the clamp so r = R and
    z = L there, the volume of -L..L is 2L."""
    from capelastic.solvers.axisymmetric.dynamics import Run, _initial_state, _perturbation

    run = Run(nh10, 1.0, AxialMap.uniform(20.0), 6, 24, "clamp")
    a, coef, phases = _perturbation(24, 0.1, None, 3)
    y = _initial_state(run, a, coef, phases)
    dyn = run.dyn
    assert np.abs(dyn.momentum(y)[1]).max() < 1e-13
    assert dyn.diagnostics(y)[0] == pytest.approx(20.0, rel=1e-13)
    assert dyn.surface_radius(y, np.array([np.pi]))[0] == pytest.approx(1.0, abs=1e-15)
    r0 = dyn.surface_radius(y, np.array([0.0]))[0]
    assert abs(r0 - 1.0) > 1e-3  # and it is perturbed


def test_paper_boundary_run_keeps_the_clamp_and_the_invariants(nh10):
    """A clamped domain (z = -10..10): the end stays at h = 1, the volume 2L, the energy decays, and
    the transient converges geometrically in N on a fixed (uniform) map."""
    runs = {N: nh10.evolve(N=N, **_PAPER_KW) for N in (24, 32, 48)}
    r = runs[48]
    assert r.status == "t_end" and r.stats["final_grid"] == [6, 48]
    assert np.abs(r.snapshot_h[:, -1] - 1.0).max() < 1e-14  # h = h0 at the clamp, every snapshot
    assert np.abs(r.volume - 20.0).max() < 1e-10 * 20.0
    E = r.energy
    assert np.all(np.diff(E) <= 1e-9 * np.abs(E).max()) and E[-1] < E[0]
    ref = r.final_r_max
    d = [abs(runs[N].final_r_max - ref) for N in (24, 32)]
    # geometric: a factor > 10 per 8 nodes (measured: 5.4e-8, 3.1e-9; 48 against 64: 5e-13)
    assert d[0] < 1e-6 and d[1] < 0.1 * d[0]
    assert runs[32].error_estimate > runs[48].error_estimate


def test_lobatto_basis_reproduces_the_fourier_run_of_a_periodic_cell(nh10, tmp_path):
    """The same periodic cell on the Legendre-Gauss-Lobatto basis (which carries the paper's clamp)
    and on the Fourier one: independent discretisations, the same transient to 1e-9; and a Lobatto
    run resumes bit for bit."""
    kw = dict(Oh=1.0, length=14.0, n=6, N=32, amplitude=0.1, mode=1, t_end=3.0, steady_tol=0.0, dt=0.05,
              space_tol=1e3)
    fourier = nh10.evolve(**kw)
    lob = nh10.evolve(basis="lobatto", output=tmp_path / "lob.h5", **kw)
    assert abs(lob.final_r_max - fourier.final_r_max) < 1e-9
    assert abs(lob.final_r_min - fourier.final_r_min) < 1e-9
    assert np.abs(lob.h - fourier.h).max() < 1e-9
    assert ce.read_result(tmp_path / "lob.h5").params["basis"] == "lobatto"
    part = nh10.evolve(basis="lobatto", output=tmp_path / "part.h5", max_steps=27, **kw)
    assert part.status == "max_steps"
    res = nh10.evolve(basis="lobatto", output=tmp_path / "part.h5", restart=tmp_path / "part.h5", **kw)
    assert np.array_equal(res.r_max, lob.r_max) and np.array_equal(res.h, lob.h)
    with pytest.raises(ce.CheckpointError, match="basis"):
        nh10.evolve(output=tmp_path / "part.h5", restart=tmp_path / "part.h5", **kw)
    with pytest.raises(ValueError, match="basis"):
        nh10.evolve(basis="fourier", **dict(kw, boundary="paper"))


def test_paper_boundary_rebuilds_its_map_with_nodes_gathered_at_the_clamp(nh10):
    """With a tight space_tol the clamped run rebuilds its map on the current surface; the rebuilt map
    gathers nodes in the layer at the clamp (a smaller metric there than mid-domain) and the clamp,
    the volume and the energy law hold through the rebuilds."""
    r = nh10.evolve(**dict(_PAPER_KW, N=24, space_tol=1e-5, dt=None))
    assert r.remaps and r.status == "t_end"
    assert np.abs(r.snapshot_h[:, -1] - 1.0).max() < 1e-14
    assert np.abs(r.volume - 20.0).max() < 1e-10 * 20.0
    E = r.energy
    assert np.all(np.diff(E) <= 1e-9 * np.abs(E).max())
    assert r.error_estimate <= 1e-5
    from capelastic.models.axisymmetric_fields import SurfaceShape, map_from_state
    from capelastic.solvers.axisymmetric.dynamics import Run, _initial_state, _perturbation

    run = Run(nh10, 1.0, AxialMap.uniform(20.0), 6, 32, "clamp")
    x = run.dyn.x_of(_initial_state(run, *_perturbation(32, 0.05, 2, None)))
    plain = AxialMap.from_shape(SurfaceShape(run.cell, x))  # the periodic monitor alone
    dZ = map_from_state(run.cell, x).dZ(np.pi)
    assert dZ < 0.3 * plain.dZ(np.pi)  # nodes gathered at the clamp


@pytest.mark.parametrize("amplitude", [0.45, 0.6, 0.9])
def test_paper_boundary_amplitude_keeps_its_meaning(nh10, amplitude):
    """The completed mode of the clamped domain is scaled to max |p| = 1: any amplitude < 1 gives a
    valid state with max h^2 = 1/(1 - a) at most (found by a review: mode 1 + its completion reached
    p = 2, and amplitude 0.6 escaped as a bare FloatingPointError)."""
    from capelastic.solvers.axisymmetric.dynamics import Run, _initial_state, _perturbation

    run = Run(nh10, 1.0, AxialMap.uniform(20.0), 6, 64, "clamp")
    y = _initial_state(run, *_perturbation(64, amplitude, 1, None))
    h = run.dyn.surface_radius(y, np.linspace(0.0, np.pi, 201))
    assert h.max() ** 2 <= 1.0 / (1.0 - amplitude) * (1 + 1e-6) and h[-1] == pytest.approx(1.0, abs=1e-14)


# --------------------------------------------------------------------------- the full period (no mirror plane)
_FULL_KW = dict(Oh=1.0, length=14.0, n=6, N=24, amplitude=0.1, mode=1, t_end=3.0, steady_tol=0.0, dt=0.05,
                space_tol=1e3)


def test_translation_invariance_of_the_discrete_forces(nh10):
    """On the full period the discrete energy, the viscous force and the kinetic terms are invariant
    under an axial translation w -> w + c: the forces sum to zero along it (the momentum law)."""
    cell = AxisymmetricCell(nh10, AxialMap.uniform(20.0), 6, 14, ends="none")
    dyn = AxisymmetricDynamics(cell, 0.7)
    rng = np.random.default_rng(5)
    y = dyn.perturbed_state(0.2, [1.0, 0.3], phases=[0.4, 2.0])
    y[dyn.su] += 1e-3 * rng.standard_normal(dyn.nu)
    y[dyn.sv] = 1e-2 * rng.standard_normal(dyn.nu)
    u, v, a, p = dyn.split(y)
    T = np.zeros(dyn.nu)
    T[dyn.nb:] = 1.0  # w -> w + 1 at every node
    R = cell.residual(np.concatenate([u, p]))[: dyn.nu]
    scale = np.abs(R).sum()
    assert abs(T @ R) < 1e-12 * scale
    assert abs(T @ dyn.viscous(u, v)) < 1e-12 * np.abs(dyn.viscous(u, v)).sum()
    # the inertia rows along T are d/dt of the axial momentum (the a-part; the b-terms are orthogonal)
    assert T @ dyn.inertia(u, v, a) == pytest.approx(dyn.axial_momentum(np.concatenate([u, a, a, p])), rel=1e-12)


def test_full_period_symmetric_start_equals_the_half_cell_and_stays_symmetric(nh10):
    """A mirror-symmetric start on the whole period (no symmetry imposed) stays symmetric to rounding
    and follows the half cell's run (symmetry imposed) to 1e-12."""
    half = nh10.evolve(**_FULL_KW)
    full = nh10.evolve(symmetric=False, **_FULL_KW)
    assert full.z_out[-1] == pytest.approx(14.0) and half.z_out[-1] == pytest.approx(7.0)
    assert abs(full.final_r_min - half.final_r_min) < 1e-12 and abs(full.final_r_max - half.final_r_max) < 1e-12
    assert np.abs(full.h - full.h[::-1]).max() < 1e-12  # h(z) = h(L - z)
    assert np.abs(full.volume - 14.0).max() < 1e-12 * 14.0


def test_full_period_random_start_conserves_momentum(nh10, momentum_log, tmp_path):
    """A random start without mirror symmetry (random phases): the axial momentum stays zero to
    rounding at every step (it is not zero by construction here), the volume stays L, the energy
    decays, and the state is really not symmetric; the map is rebuilt on the non-symmetric surface
    (a whole-period map) and the run resumes bit for bit through those rebuilds."""
    r = nh10.evolve(symmetric=False, output=tmp_path / "full.h5",
                    **dict(_FULL_KW, mode=None, seed=4, amplitude=0.2, t_end=10.0, space_tol=1e-6))
    mom = list(momentum_log)
    assert len(mom) > 100 and np.abs(mom).max() < 1e-12
    assert np.abs(r.volume - 14.0).max() < 1e-12 * 14.0
    E = r.energy
    assert np.all(np.diff(E) <= 1e-9 * np.abs(E).max())
    assert np.abs(r.h - r.h[::-1]).max() > 1e-2  # not mirror-symmetric about z = L/2
    # z = 0 and z = L are the same point of the periodic thread, though the material point Z = 0
    # has moved (no mirror plane pins it): the surface samples are periodic
    assert abs(r.h[0] - r.h[-1]) < 1e-10 and np.abs(r.snapshot_h[:, 0] - r.snapshot_h[:, -1]).max() < 1e-10
    assert r.remaps and r.params["symmetric"] is False
    assert any(not rec["map_kept"] for rec in r.remaps)  # maps rebuilt on the whole period
    back = ce.read_result(tmp_path / "full.h5")
    assert back.params["symmetric"] is False and np.array_equal(back.h, r.h)
    kw = dict(_FULL_KW, mode=None, seed=4, amplitude=0.2, t_end=10.0, space_tol=1e-6)
    part = nh10.evolve(symmetric=False, output=tmp_path / "part.h5", max_steps=77, **kw)
    assert part.status == "max_steps"
    res = nh10.evolve(symmetric=False, output=tmp_path / "part.h5", restart=tmp_path / "part.h5", **kw)
    assert np.array_equal(res.r_max, r.r_max) and np.array_equal(res.h, r.h)  # resumed bit for bit
    with pytest.raises(ce.CheckpointError, match="symmetric"):
        nh10.evolve(output=tmp_path / "part.h5", restart=tmp_path / "part.h5", **kw)


@pytest.mark.parametrize("kw,match", [(dict(symmetric=False, boundary="paper"), "symmetric"),
                                      (dict(symmetric=False, basis="lobatto"), "basis"),
                                      (dict(symmetric="no"), "symmetric")])
def test_full_period_bad_input(nh10, kw, match):
    with pytest.raises(ValueError, match=match):
        nh10.evolve(**dict(_FULL_KW, **kw))


@pytest.mark.parametrize("ends, basis", [("mirror", "fourier"), ("none", "fourier"), ("clamp", "lobatto"),
                                         ("clamp", "elements"), ("none", "elements")])
def test_constraint_rows_and_their_jacobian_alone_equal_those_of_the_full_residual(ends, basis):
    # the projections onto J = 1 evaluate the constraint rows alone; they must be the residual's
    # rows exactly (same operations), on every axial basis, at a deformed state
    from capelastic.solvers.axisymmetric.dynamics import Run, _initial_state, _perturbation

    m = ce.AxisymmetricModel(ce.NeoHookean(), 10.0)
    N = 32
    run = Run(m, 1.0, AxialMap.uniform(12.0), 6, N, ends, basis)
    a, coef, ph = _perturbation(N, 0.2, None, 3, full=ends == "none")
    y = _initial_state(run, a, coef, ph)
    x = run.dyn.x_of(y)
    x = x + 1e-3 * np.sin(np.arange(x.size))  # off the constraint: rows of order 1e-3
    rows = run.cell.constraint_rows(x)
    full = run.cell.residual(x)[run.dyn.nu:]
    assert np.max(np.abs(full)) > 1e-5
    np.testing.assert_array_equal(rows, full)
    # and the constraint block assembled alone is the full Jacobian's, rescaled rows included
    G = run.cell.constraint_jacobian(x)
    Jf = run.cell.jacobian(x)
    Jf = Jf.toarray() if hasattr(Jf, "toarray") else Jf
    G = G.toarray() if hasattr(G, "toarray") else G
    np.testing.assert_allclose(G, Jf[run.dyn.nu:, :run.dyn.nu], rtol=0, atol=1e-13 * np.max(np.abs(G)))


def test_whole_period_map_puts_its_nodes_where_it_means_to(nh10):
    # the map rebuilt on a whole period (no mirror plane) equidistributes the monitor along the
    # *current* surface: the surface material at its new nodes lies at the current positions the
    # equidistribution chose (exact, not slender kinematics: a non-symmetric state's sections
    # shear, and dZ = h^2 dz put the nodes up to ~1 h0 off); on a mirror-symmetric surface the map
    # is mirror-symmetric
    from capelastic.models.axisymmetric_fields import SurfaceShape, map_from_state
    from capelastic.solvers.axisymmetric.dynamics import Run, _initial_state, _perturbation

    L, N = 24.8437627692, 32
    full = Run(nh10, 1.0, AxialMap.uniform(L), 8, N, "none", None)
    y = _initial_state(full, *_perturbation(N, 0.3, None, 7, full=True))
    x = full.dyn.x_of(y).copy()
    # shear the sections (z depends on R, as when a bead moves along the axis): the surface's
    # Z(z) is then no longer int h^2 dz
    cell = full.cell
    w = cell.unpack(x)["w"]
    w += 0.5 * (cell.radial.t_z - 0.5)[:, None] * np.sin(cell.grid.s + 0.3)[None, :]
    mf = map_from_state(full.cell, x)
    assert mf.span == 2 * np.pi
    s = np.linspace(0.0, 2 * np.pi, 257)
    dz = mf.dZ(s)
    assert np.max(dz) / np.min(dz) > 1.2  # a graded map, not the uniform one
    shape = SurfaceShape(full.cell, x)
    z_now = shape._z(full.cell.s_of_Z(mf.Z(s)))  # current z of the surface material at the nodes
    assert np.max(np.abs(z_now - mf.slender_z(s))) < 1e-10 * L
    sym = Run(nh10, 1.0, AxialMap.uniform(L), 8, N, "none", None)
    ys = _initial_state(sym, *_perturbation(N, 0.3, 1, None, full=True)[:2])
    ms = map_from_state(sym.cell, sym.dyn.x_of(ys))
    h = np.linspace(0.0, np.pi, 1001)
    assert np.max(np.abs(ms.Z(2 * np.pi - h) - (L - ms.Z(h)))) < 1e-12 * L
    with pytest.raises(ValueError, match="whole period"):
        AxisymmetricCell(nh10, mf, 6, 16)  # a whole period's map on a half cell
    with pytest.raises(ValueError, match="span"):
        AxialMap(L, [L / 4, L / 4], span=1.0)


def test_surface_extrema_are_located_not_sampled(nh10):
    # on a whole period the bead sits anywhere: the extremum between the 4N + 1 samples is located
    # (Newton on the interpolant); an independent bounded minimisation of the same interpolant agrees
    from scipy.optimize import minimize_scalar

    from capelastic.solvers.axisymmetric.dynamics import Run, _initial_state, _perturbation

    N = 16
    run = Run(nh10, 1.0, AxialMap.uniform(14.0), 6, N, "none", None)
    a, coef, ph = _perturbation(N, 0.3, None, 7, full=True)
    y = _initial_state(run, a, coef, ph)
    dyn = run.dyn
    lo, hi = dyn.surface_extrema(y)
    ss = np.linspace(0.0, 2 * np.pi, 4 * N + 1)
    r = dyn.surface_radius(y, ss)
    for f, j, got in ((lambda s: dyn.surface_radius(y, np.array([s]))[0], int(np.argmin(r)), lo),
                      (lambda s: -dyn.surface_radius(y, np.array([s]))[0], int(np.argmax(r)), -hi)):
        ref = minimize_scalar(f, bounds=(ss[max(j - 1, 0)], ss[min(j + 1, len(ss) - 1)]), method="bounded",
                              options={"xatol": 1e-12})
        assert abs(ref.fun - got) < 1e-12
    assert lo < r.min() - 1e-6 or hi > r.max() + 1e-6  # the samples alone would have been off


@pytest.mark.parametrize("basis, N", [("fourier", 32), ("elements", 64)])
def test_surface_extrema_are_located_through_the_seam_of_a_whole_period(nh10, basis, N):
    # s = 0 and s = 2 pi are one point of a whole period: a bead whose top lies just before
    # s = 2 pi has its extreme sample at s = 0 (argmax takes the first of the two equal values),
    # and its window must wrap (found by review: clipped at s = 0 the located r_max was the
    # sample, 1.1e-5 off on elements, 4.3e-5 on the Fourier period); the mirror image is a control
    from capelastic.models.axisymmetric_dynamics import AxisymmetricDynamics

    cell = AxisymmetricCell(nh10, AxialMap.uniform(14.0), 6, N, ends="none", basis=basis)
    dyn = AxisymmetricDynamics(cell, 1.0)
    ds = 2 * np.pi / (4 * cell.grid.N)  # the sample spacing of surface_extrema
    fine = np.linspace(0.0, 2 * np.pi, 400001)
    for phi in (3 * ds / 8, -3 * ds / 8):  # the top at s = 2 pi - 3 ds / 8, and at s = 3 ds / 8
        y = dyn.perturbed_state(0.3, [1.0], phases=[phi])
        r = dyn.surface_radius(y, fine)
        lo, hi = dyn.surface_extrema(y)
        assert abs(hi - r.max()) < 1e-10 and abs(lo - r.min()) < 1e-10


def test_whole_period_random_start_follows_the_thread_to_the_periodic_state(nh10):
    # a non-symmetric start on a whole period: the maps rebuilt on the surface follow the bead
    # wherever it forms; the steady state is the periodic state (moved along the axis), within the
    # run's own error estimate, on N <= 64 (the uniform map needed N = 192 for the same run)
    L = 2 * math.pi / nh10.fastest_mode(1.0).q
    ref = nh10.periodic_state(L)
    r = nh10.evolve(Oh=1.0, length=L, symmetric=False, n=8, N=32, amplitude=0.05, mode=None, seed=3,
                    steady_tol=1e-6, rtol=1e-3, space_tol=1e-5)
    assert r.status == "steady"
    assert any(not rec["map_kept"] for rec in r.remaps) and r.stats["final_grid"][1] <= 64
    err = max(abs(r.final_r_min - ref.r_min), abs(r.final_r_max - ref.r_max))
    assert err < r.error_estimate <= 1e-5
    assert np.abs(r.volume - L).max() < 1e-10 * L


def _cell_start():
    """The controller tests' case: a periodic alpha = 10 cell (Fourier, n = 6, N = 32) from a 5 %
    mode-1 start at rest; returns (run, y0)."""
    from capelastic.solvers.axisymmetric import dynamics as D

    m = ce.AxisymmetricModel(ce.NeoHookean(), 10.0)
    L = 2 * np.pi / m.fastest_mode(1.0).q
    return D._initial_run(m, 1.0, L, 6, 32, 0.05, 1, None, 1e-4, 256)


def _no_history(y, dt):
    """A controller state (yn, ym1, yJ, tinfo, iinfo) at y with no history and no matrix."""
    return y, y, y, np.array([0.0, 0.0, dt, 0.0]), np.array([1, 0, 0, 0, 0], dtype=np.int64)


def _advance(run, state, k, callbacks=None, rtol=1e-4, newton_tol=3e-2):
    """k steps of the shared controller from copies of ``state`` with the run's callbacks (or
    those given); returns the new state and the k diagnostics rows (t, dt, ..., error)."""
    from capelastic.numerics import bdf2
    from capelastic.results.axisymmetric_evolution import DIAG_NAMES

    dyn = run.dyn
    yn, ym1, yJ, tinfo, iinfo = (np.array(a, copy=True) for a in state)
    buf = np.zeros((k, len(DIAG_NAMES)))
    _, rows = bdf2.advance(*(callbacks or run.callbacks()), np.zeros(1), np.zeros(1, dtype=np.int64), dyn.mass,
                           dyn.steady_mask, dyn.error_mask, np.zeros(dyn.n, dtype=np.int64), yn, ym1, yJ, tinfo,
                           iinfo, np.inf, np.inf, k, rtol, 1e-9, 0.0, 0.0, newton_tol, buf)
    assert rows == k
    return (yn, ym1, yJ, tinfo, iinfo), buf


def test_restart_step_predicts_the_error_of_the_bdf1_step():
    """``restart_step`` sizes the BDF1 step that restarts the BDF2 history after a grid event from
    the state's acceleration (the controller's BDF1 estimate h/2 (v1 - v0) ~ h^2/2 |a|, target
    0.5): from a start whose capillary pressure accelerates the thread, one BDF1 step of that size
    passes the error test with an estimate near the target, one of four times that size fails it,
    and a quarter of it has a 16x smaller estimate (the h^2 law)."""
    from capelastic.solvers.axisymmetric import dynamics as D

    run, y0 = _cell_start()
    rtol, atol = 1e-4, 1e-9

    def bdf1(y, step):  # one step with no history: (rejections, the step taken, its error estimate)
        state, buf = _advance(run, _no_history(y, step), 1, newton_tol=1e-6)
        return int(state[4][2]), float(buf[0, 1]), float(buf[0, -1])

    # the start is at rest with a = 0 (no a-priori step); ten steps later the thread accelerates
    assert D.restart_step(run.dyn, y0, rtol, atol) == np.inf
    y = _advance(run, _no_history(y0, 1e-2), 10, newton_tol=1e-6)[0][0]
    h = D.restart_step(run.dyn, y, rtol, atol)
    assert 0 < h < np.inf
    rejected, taken, err = bdf1(y, h)
    assert rejected == 0 and taken == h and abs(err / 0.5 - 1) < 0.2  # measured 0.487
    rejected4, taken4, _ = bdf1(y, 4 * h)
    assert rejected4 >= 1 and taken4 < 4 * h
    err_quarter = bdf1(y, h / 4)[2]
    assert abs(16 * err_quarter / err - 1) < 0.2  # the h^2 law it rests on (measured 1.02)


def test_newton_matrix_is_factored_at_the_predictor():
    """The shared controller factors its Newton matrix at the step's predictor, which is closer to
    the step's solution than the last accepted state (the Hermite predictor's error is O(h^3),
    y_{n+1} - y_n is O(h)): at every fresh factorisation of a transient the factored positions
    are at least 4x closer to the accepted solution than y_n (measured 5-500x; on the slow phase
    of the Fig. 1 run the matrix at y_n made Newton fail at every step of the controller's size,
    docs/benchmarks.md)."""
    run, y0 = _cell_start()
    su = run.dyn.su
    rhs, factor, solve, diag, project = run.callbacks()
    events = []

    def spy_factor(y, out, w, iw):
        events.append(("factor", y.copy()))
        return factor(y, out, w, iw)

    def spy_project(y, yprev, w, iw):
        events.append(("accept", y.copy(), yprev.copy()))
        return project(y, yprev, w, iw)

    _advance(run, _no_history(y0, 1e-2), 40, callbacks=(rhs, spy_factor, solve, diag, spy_project))
    ratios = []
    for k, ev in enumerate(events[:-1]):
        nxt = events[k + 1]
        if ev[0] == "factor" and nxt[0] == "accept" and k > 0:  # a fresh matrix, then that step accepted
            yJ_, (ynew, yold) = ev[1], nxt[1:]
            ratios.append(np.abs(yJ_[su] - ynew[su]).max() / np.abs(yold[su] - ynew[su]).max())
    # measured 0.18 at the first (the history barely started) falling to 2e-3; at y_n it is 1
    assert len(ratios) >= 3 and max(ratios) < 0.25 and min(ratios) < 0.01, ratios


def test_a_matrix_that_cannot_be_factored_at_the_predictor_is_factored_at_the_last_state():
    """Where the factorisation at the predictor fails (here made to fail once, at the second fresh
    factorisation), the controller factors at y_n and keeps going with the plain run's
    rejections, and a run resumed from the state it holds after 40 steps continues bit for bit
    as the uninterrupted one."""
    run, y0 = _cell_start()
    rhs, factor, solve, diag, project = run.callbacks()
    seen = []

    def failing_once(y, out, w, iw):
        seen.append(y.copy())
        return 0 if len(seen) == 2 else factor(y, out, w, iw)

    start = _no_history(y0, 1e-2)
    state, _ = _advance(run, start, 40, callbacks=(rhs, failing_once, solve, diag, project))
    assert len(seen) >= 4 and not np.array_equal(seen[1], seen[2])  # the predictor, then y_n
    plain, _ = _advance(run, start, 40)
    assert int(state[4][2]) == int(plain[4][2])  # no step rejected for it (the plain run's rejections)
    assert np.abs(state[0] - plain[0]).max() < 1e-6  # the same steps, to the Newton tolerance
    resumed, buf_resumed = _advance(run, state, 10)  # a new call refactors at the (y_J, c_J) it holds
    seen.clear()
    full, buf_full = _advance(run, start, 50, callbacks=(rhs, failing_once, solve, diag, project))
    assert np.array_equal(resumed[0], full[0]) and np.array_equal(buf_resumed, buf_full[40:])


def test_the_step_after_each_grid_event_is_bounded_by_the_restart_step(nh10, monkeypatch):
    """evolve calls restart_step once per grid event, and the next step is at most that long;
    with a fixed dt it is never called."""
    from capelastic.solvers.axisymmetric import dynamics as D

    real, calls = D.restart_step, []

    def spy(dyn, y, rtol, atol, target=0.5):
        calls.append(real(dyn, y, rtol, atol, target))
        return calls[-1]

    monkeypatch.setattr(D, "restart_step", spy)
    r = nh10.evolve(**_RESTART_KW)
    assert r.remaps and len(calls) == len(r.remaps)
    for rec, h in zip(r.remaps, calls):
        assert 0 < h < np.inf
        j = int(np.searchsorted(r.t, rec["t"]))  # the row of the step that ended at the event
        assert r.t[j] == rec["t"] and r.dt[j + 1] <= h * (1 + 1e-12)  # the first step on the new grid
    calls.clear()
    r = nh10.evolve(**dict(_RESTART_KW, dt=0.05))
    assert r.remaps and not calls
