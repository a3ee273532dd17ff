"""Slender dynamics: dispersion relation, numerical spectrum, time stepping, checkpoints, CLI.

Physics truths tested: the sympy linearisation reduces to ``eq:dispersion``; the closed forms
(``eq:star``, q_m) against brute-force maximisation; the eigenvalues of the discretised linearised
equations (an independent route through the time stepper's Jacobian) against the closed form to
1e-8; the onset minimum sqrt(32) at h_b = 2^(-1/6); second-order convergence in time and space
(polyfit); exact volume conservation; monotone energy decay; early growth at the linear rate;
uniform pbar and T at steady state; bit-for-bit restarts.
"""

from __future__ import annotations

import json
import math

import h5py
import attrs
import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

import capelastic as ce
from capelastic.errors import CheckpointError, NoSolutionError
from capelastic.solvers.slender import dispersion as D
from capelastic.solvers.slender import timestepping as TS

EPS = np.finfo(float).eps


@pytest.fixture(scope="module")
def nh50():
    return ce.SlenderModel(ce.NeoHookean(), 50.0)


@pytest.fixture(scope="module")
def steady50(nh50, tmp_path_factory):
    """alpha = 50, Oh = 1, one fastest wavelength, 1% mode-1 perturbation, run to steady state."""
    fm = nh50.fastest_mode(1.0)
    out = tmp_path_factory.mktemp("steady") / "run.h5"
    r = nh50.evolve(Oh=1.0, length=fm.wavelength, n=64, mode=1, amplitude=0.01, output=out, steady_tol=1e-8)
    return fm, r


# --------------------------------------------------------------------------- dispersion
def test_sympy_linearisation_reduces_to_paper_dispersion(nh50):
    from capelastic.models.slender import alpha_s_, h

    om, q, Oh = sp.symbols("omega q Oh")
    Dx = D.dispersion_expr(nh50, om, q, Oh)
    paper = om**2 + 3 * Oh * q**2 * om - sp.Rational(1, 2) * (q**2 * (1 - 6 / alpha_s_) - q**4)  # eq:dispersion
    assert sp.simplify(Dx.subs(h, 1) - paper) == 0
    general = om**2 + 3 * Oh * q**2 * om - q**2 * h / 2 * ((1 - nh50.spinodal_expr / alpha_s_) / h**2 - q**2)
    assert sp.simplify(Dx - general) == 0


def test_sympy_linearisation_general_law_mooney_rivlin():
    from capelastic.models.slender import alpha_s_, h

    m = ce.SlenderModel(ce.MooneyRivlin(ratio=0.7), 30.0, prestretch=1.4)
    om, q, Oh = sp.symbols("omega q Oh")
    Dx = D.dispersion_expr(m, om, q, Oh)
    general = om**2 + 3 * Oh * q**2 * om - q**2 * h / 2 * ((1 - m.spinodal_expr / alpha_s_) / h**2 - q**2)
    diff = (Dx - general).subs({h: m.base_radius, alpha_s_: 30.0, sp.Symbol("ratio", positive=True): 0.7})
    diff = diff.subs({s: 0.7 for s in diff.free_symbols if s.name == "ratio"})
    for qv, ov, Ohv in [(0.3, 0.1, 1.0), (1.2, -0.4, 0.2)]:
        assert abs(complex(diff.subs({q: qv, om: ov, Oh: Ohv}))) < 1e-12


def test_growth_rate_is_root_of_eq_dispersion(nh50):
    q = np.linspace(0.0, 1.5, 301)
    for Oh in (0.0, 0.3, 1.0, 10.0):
        w = nh50.growth_rate(q, Oh)
        res = w**2 + 3 * Oh * q**2 * w - 0.5 * (q**2 * (1 - 6 / 50) - q**4)
        real = 9 * Oh**2 * q**4 + 2 * (q**2 * (1 - 6 / 50) - q**4) >= 0
        assert np.all(np.abs(res[real]) < 1e-14)
        # damped oscillations: real part -3 Oh q^2 / 2
        assert np.allclose(w[~real], -1.5 * Oh * q[~real] ** 2, rtol=1e-14)
        qm = math.sqrt(1 - 6 / 50)
        assert np.all(w[(q > 0) & (q < qm)] > 0)
        # beyond the cut-off: damped (Oh > 0) or neutral inviscid oscillations (Oh = 0)
        assert np.all(w[q > qm] < 0) if Oh > 0 else np.all(w[q > qm] == 0)


def test_fastest_mode_matches_eq_star_and_brute_force(nh50):
    for Oh in (0.0, 0.5, 1.0, 4.0):
        fm = nh50.fastest_mode(Oh)
        star = math.sqrt(1 - 6 / 50) / math.sqrt(2 + 3 * math.sqrt(2) * Oh)  # eq:star
        assert fm.q == pytest.approx(star, rel=1e-14)
        assert fm.q_m == pytest.approx(math.sqrt(1 - 6 / 50), rel=1e-14)
        from scipy.optimize import minimize_scalar

        r = minimize_scalar(lambda x: -nh50.growth_rate(x, Oh), bounds=(1e-6, fm.q_m), method="bounded",
                            options={"xatol": 1e-12})
        assert -r.fun == pytest.approx(fm.omega, rel=1e-12)
        assert r.x == pytest.approx(fm.q, rel=1e-5)
        assert abs(nh50.growth_rate(fm.q_m, Oh)) < 1e-15


def test_fastest_mode_prestretched_gent_brute_force():
    m = ce.SlenderModel(ce.Gent(Jm=8.0), 25.0, prestretch=1.5)
    fm = m.fastest_mode(0.7)
    q = np.linspace(1e-4, fm.q_m, 20001)
    w = m.growth_rate(q, 0.7)
    assert w.max() <= fm.omega * (1 + 1e-12)
    assert abs(q[np.argmax(w)] - fm.q) < 2 * (q[1] - q[0])


def test_stable_thread_has_no_fastest_mode():
    m = ce.SlenderModel(ce.NeoHookean(), 5.0)
    with pytest.raises(NoSolutionError, match="alpha_s"):
        m.fastest_mode(1.0)
    assert np.all(m.growth_rate(np.linspace(0.01, 2, 50), 1.0) < 0)


def test_onset_over_prestretch_minimum_sqrt32():
    from scipy.optimize import minimize_scalar

    assert D.onset(ce.NeoHookean()) == pytest.approx(6.0, rel=1e-14)
    r = minimize_scalar(lambda s: D.onset(ce.NeoHookean(), math.exp(s)), bounds=(-0.5, 1.0), method="bounded",
                        options={"xatol": 1e-10})
    hb = math.exp(r.x) ** -0.5
    assert r.fun == pytest.approx(math.sqrt(32), rel=1e-12)
    assert hb == pytest.approx(2 ** (-1 / 6), rel=1e-6)


@pytest.mark.parametrize("material,alpha,prestretch,Oh,qfac", [
    (ce.NeoHookean(), 50.0, 1.0, 1.0, 1.0),
    (ce.NeoHookean(), 50.0, 1.0, 0.0, 1.3),
    (ce.Gent(Jm=6.0), 30.0, 1.3, 0.5, 0.8),
])
def test_linear_spectrum_matches_growth_rate(material, alpha, prestretch, Oh, qfac):
    m = ce.SlenderModel(material, alpha, prestretch=prestretch)
    q = m.fastest_mode(Oh).q * qfac
    s = m.linear_spectrum(q, Oh)
    assert abs(s.omega - m.growth_rate(q, Oh)) < 1e-8
    # unextrapolated grids converge at least at second order (polyfit of log error)
    assert s.order > 1.8


def test_linear_spectrum_stable_mode():
    m = ce.SlenderModel(ce.NeoHookean(), 50.0)
    q = 1.2  # beyond the cut-off: decaying (real) mode
    s = m.linear_spectrum(q, 1.0)
    assert s.omega < 0
    assert abs(s.omega - m.growth_rate(q, 1.0)) < 1e-8


def test_dispersion_bad_input(nh50):
    with pytest.raises(ValueError, match="Oh"):
        nh50.growth_rate(0.3, -1.0)
    with pytest.raises(ValueError, match="q"):
        nh50.linear_spectrum(-0.3, 1.0)
    with pytest.raises(ValueError, match="n="):
        nh50.linear_spectrum(0.3, 1.0, n=(16, 48))


def test_statics_do_not_compile_dynamics():
    @attrs.define(frozen=True)
    class FreshLaw(ce.NeoHookean):  # a structure of its own: nothing compiled for it yet
        pass

    m = ce.SlenderModel(FreshLaw(), 20.0)
    m.spinodal(1.0)
    m.fastest_mode(1.0)
    assert set(m.physics.kernel_sets) == {"uniform"}
    assert "dynamics" not in m.physics.derived


# --------------------------------------------------------------------------- discretisation
@pytest.mark.parametrize("boundary", ["periodic", "paper"])
def test_jacobian_matches_finite_differences(nh50, boundary):
    disc = TS._Discretisation(nh50, 12.0, 24, boundary)
    rng = np.random.default_rng(1)
    y = disc.uniform_state()
    y[: disc.N] *= 1 + 0.2 * np.cos(np.pi * disc.zc / 12.0)
    v = 0.1 * rng.standard_normal(disc.nv)
    if boundary == "paper":
        v[0] = v[-1] = 0
    y[disc.N:] = v
    J = disc.jacobian_dense(y, 0.8)
    dy = rng.standard_normal(y.size)
    if boundary == "paper":
        dy[disc.N] = dy[-1] = 0
    errs = []
    for e in (1e-3, 5e-4, 2.5e-4):
        fd = (disc.rhs(y + e * dy, 0.8) - disc.rhs(y - e * dy, 0.8)) / (2 * e)
        errs.append(np.abs(fd - J @ dy).max())
    # Taylor test: central differences converge to J dy at second order
    slope = np.polyfit(np.log([1e-3, 5e-4, 2.5e-4]), np.log(errs), 1)[0]
    assert slope > 1.9


# --------------------------------------------------------------------------- time stepping
def test_time_convergence_order(nh50):
    L = nh50.fastest_mode(1.0).wavelength
    kw = dict(Oh=1.0, length=L, n=32, mode=1, amplitude=0.2, t_end=8.0, output=None)
    ref = nh50.evolve(dt=0.4 / 64, **kw)
    dts = np.array([0.4, 0.2, 0.1, 0.05])
    errs = [np.abs(nh50.evolve(dt=d, **kw).h - ref.h).max() for d in dts]
    slope = np.polyfit(np.log(dts), np.log(errs), 1)[0]
    assert 1.85 < slope < 2.2


def test_space_convergence_order(nh50):
    L = nh50.fastest_mode(1.0).wavelength
    ns = [16, 32, 64, 128]
    vals = []
    for n in ns:
        r = nh50.evolve(Oh=1.0, length=L, n=n, mode=1, amplitude=0.2, t_end=15.0, rtol=1e-10, atol=1e-12,
                        output=None)
        vals.append([r.energy[-1], 2 * np.mean(r.h**2 * np.cos(2 * np.pi * r.z / L))])
    vals = np.array(vals)
    diffs = np.abs(np.diff(vals, axis=0))  # |u_n - u_2n| ~ dz^p
    for k in range(vals.shape[1]):
        slope = np.polyfit(np.log(1.0 / np.array(ns[:-1])), np.log(diffs[:, k]), 1)[0]
        assert 1.85 < slope < 2.3


def test_steady_run_invariants(nh50, steady50):
    fm, r = steady50
    assert r.status == "steady"
    V0 = r.volume[0]
    assert V0 == pytest.approx(fm.wavelength, rel=1e-14)  # volume of the unperturbed cylinder
    assert np.abs(r.volume - V0).max() < 50 * EPS * V0 * math.sqrt(r.t.size)
    E = r.energy
    assert np.all(np.diff(E) <= 16 * EPS * np.abs(E).max())
    assert E[-1] < E[0] - 1.0  # a large release of elastocapillary energy
    # the thread ended in a non-uniform state with the fastest wavelength's volume
    assert r.h.max() > 1.5 and r.h.min() < 0.5


def test_steady_state_uniform_pressure_and_tension(nh50, steady50):
    from capelastic.models.slender import h, hp, hpp, pbar_

    fm, r = steady50
    disc = TS._Discretisation(nh50, fm.wavelength, 64, "periodic")
    y = np.concatenate([r.h**2, r.v])
    P = disc.pressure(y)
    # discrete momentum balance at rest: the discrete pressure is uniform to the steady tolerance
    assert P.max() - P.min() < 1e-6
    # the continuous pbar(h, h', h'') and T(h, h'; pbar) (model expressions) are uniform up to O(dz^2)
    pf = sp.lambdify((h, hp, hpp, sp.Symbol("alpha", positive=True)), nh50.pressure_expr, "numpy")
    tf = sp.lambdify((h, hp, pbar_, sp.Symbol("alpha", positive=True)), nh50.tension_expr, "numpy")
    spreads = []
    for n in (64, 128):
        rr = r if n == 64 else nh50.evolve(Oh=1.0, length=fm.wavelength, n=n, mode=1, amplitude=0.01, output=None)
        dz = fm.wavelength / n
        hh = rr.h
        h1 = (np.roll(hh, -1) - np.roll(hh, 1)) / (2 * dz)
        h2 = (np.roll(hh, -1) - 2 * hh + np.roll(hh, 1)) / dz**2
        p = pf(hh, h1, h2, 50.0)
        T = tf(hh, h1, np.mean(p), 50.0)
        spreads.append((np.ptp(p), np.ptp(T)))
    spreads = np.array(spreads)
    assert np.all(spreads[0] < 0.05)
    assert np.all(spreads[0] / spreads[1] > 3.0)  # second order: ratio ~ 4


def test_early_growth_rate_matches_dispersion(nh50):
    fm = nh50.fastest_mode(1.0)
    L = fm.wavelength
    # steady_tol far below the initial accelerations (~1e-8) of this nearly uniform state
    r = nh50.evolve(Oh=1.0, length=L, n=64, mode=1, amplitude=1e-7, t_end=60.0, snapshot_dt=10.0, rtol=1e-9,
                    atol=1e-14, steady_tol=1e-30, output=None)
    assert r.status == "t_end" and np.allclose(r.snapshot_t[1:], np.arange(10, 70, 10), atol=5.0)
    amp = np.array([np.abs(np.mean(hh**2 * np.exp(-2j * np.pi * r.z / L))) for hh in r.snapshot_h])
    t = r.snapshot_t
    sel = (t >= 30) & (t <= 60)  # the decaying branch has died out (rate difference ~0.5)
    rate = np.polyfit(t[sel], np.log(amp[sel]), 1)[0]
    assert rate == pytest.approx(fm.omega, rel=2e-4)


def test_restart_reproduces_uninterrupted_run(nh50, tmp_path):
    L = nh50.fastest_mode(1.0).wavelength
    kw = dict(Oh=1.0, length=L, n=48, mode=1, amplitude=0.01, t_end=120.0, checkpoint_every=50)
    full = nh50.evolve(output=tmp_path / "full.h5", **kw)
    part = nh50.evolve(output=tmp_path / "part.h5", max_steps=137, **kw)
    assert part.status == "max_steps" and part.t[-1] < 120.0
    res = nh50.evolve(output=tmp_path / "part.h5", restart=tmp_path / "part.h5", **kw)
    assert res.status == full.status
    assert res.t[-1] == full.t[-1]
    assert np.array_equal(res.h, full.h) and np.array_equal(res.v, full.v)
    assert np.array_equal(res.t, full.t) and np.array_equal(res.energy, full.energy)
    # resuming into a new file, and from a wall-time interruption
    part2 = nh50.evolve(output=tmp_path / "p2.h5", wall_time=1e-9, **kw)
    assert part2.status == "wall_time"
    res2 = nh50.evolve(output=tmp_path / "p3.h5", restart=tmp_path / "p2.h5", **kw)
    assert np.array_equal(res2.h, full.h)
    from capelastic.results.evolution import EvolutionResult

    back = EvolutionResult.from_hdf5(tmp_path / "p3.h5")
    assert np.array_equal(back.h, full.h) and np.array_equal(back.t, full.t)
    with h5py.File(tmp_path / "full.h5") as f:
        assert f["snapshots/h"].dims[0][0].name.endswith("t")
        assert f.attrs["kind"] == "slender-evolution" and f.attrs["alpha"] == 50.0


def test_a_failed_run_is_recorded_and_a_resumed_file_drops_the_previous_end(nh50, tmp_path, fail_step, interrupt_step):
    """The slender driver shares the full one's record of a failed step (status "failed", the last
    accepted state, the message in stats; resumable bit for bit), and a file reopened to resume
    drops the previous end, so a resume killed midway reads as interrupted (status None)."""
    L = nh50.fastest_mode(1.0).wavelength
    kw = dict(Oh=1.0, length=L, n=48, mode=1, amplitude=0.01, t_end=60.0, checkpoint_every=50)
    full = nh50.evolve(output=tmp_path / "full.h5", **kw)
    path = tmp_path / "failed.h5"
    restore = fail_step("advance_compiled", 3)
    with pytest.raises(ce.ConvergenceError, match="step size underflow") as exc:
        nh50.evolve(output=path, **kw)
    restore()
    back = ce.read_result(path)
    assert back.status == "failed" and back.stats["failure"] == str(exc.value)
    assert exc.value.diagnostics["output"] == str(path.resolve()) and back.t[-1] == exc.value.diagnostics["t"] > 0
    there = nh50.evolve(output=tmp_path / "there.h5", max_steps=back.stats["accepted"], **kw)
    assert np.array_equal(back.h, there.h) and np.array_equal(back.t, there.t)
    res = nh50.evolve(output=path, restart=path, **kw)
    assert res.status == full.status and np.array_equal(res.h, full.h) and np.array_equal(res.t, full.t)
    part = tmp_path / "part.h5"
    nh50.evolve(output=part, max_steps=60, **kw)
    assert ce.read_result(part).status == "max_steps"
    interrupt_step("advance_compiled", 2)  # a kill after some steps
    with pytest.raises(KeyboardInterrupt):
        nh50.evolve(output=part, restart=part, **kw)
    assert ce.read_result(part).status is None


def test_result_hdf5_round_trip(nh50, steady50, tmp_path):
    _, r = steady50
    r.to_hdf5(tmp_path / "copy.h5")
    b = TS.read_evolution(tmp_path / "copy.h5")
    assert np.array_equal(b.h, r.h) and np.array_equal(b.energy, r.energy)
    assert b.params["boundary"] == "periodic" and b.status == "steady"


@pytest.mark.parametrize("boundary", ["periodic", "paper"])
@settings(deadline=None, max_examples=4)
@given(alpha=st.floats(8.0, 300.0), Oh=st.floats(0.2, 3.0), seed=st.integers(0, 2**31 - 1),
       amp=st.floats(1e-3, 0.1))
def test_energy_decay_and_volume_conservation_random(boundary, alpha, Oh, seed, amp):
    m = ce.SlenderModel(ce.NeoHookean(), alpha)
    r = m.evolve(Oh=Oh, length=20.0, n=40, boundary=boundary, amplitude=amp, seed=seed, t_end=15.0, output=None)
    E = r.energy
    assert np.all(np.diff(E) <= 16 * EPS * np.abs(E).max())
    assert np.abs(r.volume - r.volume[0]).max() < 50 * EPS * r.volume[0] * math.sqrt(r.t.size)
    assert r.volume[0] == pytest.approx(20.0, rel=1e-14)
    if boundary == "periodic":  # no wall: the total momentum (zero at rest) is conserved to round-off
        assert abs(_momentum(r)) < 1e-13 * 20.0


def _momentum(r):
    """dz sum_j Abar_j v_j of the final state (periodic faces: face j between cells j-1 and j)."""
    A = r.h ** 2
    return float(np.sum(0.5 * (np.roll(A, 1) + A) * r.v) * r.params["length"] / A.size)


def test_periodic_momentum_conserved_and_steady_without_drift(nh50):
    """Issue 8 item 11: from a random perturbation the scheme used to create a uniform drift
    (momentum -2.8e-4 at t = 300, decaying so slowly that "steady" came at t = 38 676, triggered by
    the drift).  With the momentum restored each step it stays at round-off, the pattern stops, and
    the state reached is the symmetric one-wavelength pattern: the same h_max as a mode-1 start."""
    L = nh50.fastest_mode(1.0).wavelength
    kw = dict(Oh=1.0, length=L, n=128, amplitude=0.01, output=None, progress=False)
    r = nh50.evolve(seed=1, t_end=300.0, **kw)
    assert abs(_momentum(r)) < 1e-12 * L
    assert r.status == "steady" and r.t[-1] < 300.0
    sym = nh50.evolve(mode=1, t_end=300.0, **kw)
    assert sym.status == "steady"
    # a mirror-symmetric start stays symmetric: h(z_i) = h(z_{N-1-i}) about z = 0 (cells at (i+1/2) dz)
    assert np.abs(sym.h - sym.h[::-1]).max() < 1e-12
    # the same discrete steady state up to a translation (not a whole number of cells): the bead
    # tops, interpolated (a parabola through the largest cell value and its neighbours, not the
    # largest grid value), agree to the O(dz^2) discretisation error; the continuum top is 2.02760
    assert _top(r.h) == pytest.approx(_top(sym.h), abs=3e-6)  # measured 3.0e-7
    assert _top(sym.h) == pytest.approx(2.0275981712, abs=4e-4)  # n = 128: 2.7e-4 (second order)


def _top(h):
    k = int(np.argmax(h))
    a, b, c = h[k - 1], h[k], h[(k + 1) % h.size]
    return float(b + (a - c) ** 2 / (8 * (2 * b - a - c)))


def test_paper_boundary_conditions(nh50):
    r = nh50.evolve(Oh=1.0, length=30.0, n=120, boundary="paper", amplitude=0.01, seed=3, t_end=80.0, output=None)
    assert r.v[0] == 0.0 and r.v[-1] == 0.0
    assert r.volume[0] == pytest.approx(30.0, rel=1e-14)
    E = r.energy
    assert np.all(np.diff(E) <= 16 * EPS * np.abs(E).max())


def test_user_initial_profile(nh50):
    L = 10.0
    z = np.linspace(0, L, 201)[:-1]
    hh = np.sqrt(1 + 0.05 * np.cos(2 * np.pi * z / L))
    r = nh50.evolve(Oh=1.0, length=L, n=50, initial=(z, hh, np.zeros_like(z)), t_end=1.0, output=None)
    assert r.volume[0] == pytest.approx(L, rel=1e-3)
    assert r.status == "t_end" and r.t[-1] == 1.0


def test_evolve_bad_input(nh50, tmp_path):
    with pytest.raises(ValueError, match="Oh"):
        nh50.evolve(Oh=-1.0, length=10.0, output=None, t_end=1.0)
    with pytest.raises(ValueError, match="length"):
        nh50.evolve(Oh=1.0, length=0.0, output=None, t_end=1.0)
    with pytest.raises(ValueError, match=r"length=1e-300 .* admissible range"):  # was "h^2 <= 0"
        nh50.evolve(Oh=1.0, length=1e-300, n=32, output=None, t_end=1.0)
    for kw in ({"snapshot_dt": -1.0}, {"newton_tol": -1.0}, {"n": 10.5}):
        with pytest.raises(ValueError, match=next(iter(kw))):
            nh50.evolve(Oh=1.0, length=10.0, output=None, t_end=1.0, **{"n": 16, **kw})
    with pytest.raises(ValueError, match="too coarse"):
        nh50.evolve(Oh=1.0, length=10.0, n=16, mode=4, output=None, t_end=1.0)
    with pytest.raises(ValueError, match="boundary"):
        nh50.evolve(Oh=1.0, length=10.0, boundary="wall", output=None, t_end=1.0)
    bad = tmp_path / "garbage.h5"
    bad.write_bytes(b"not an hdf5 file at all")
    with pytest.raises(CheckpointError, match="not a readable HDF5"):
        nh50.evolve(Oh=1.0, length=10.0, n=16, restart=bad, output=None, t_end=1.0)
    foreign = tmp_path / "foreign.h5"
    with h5py.File(foreign, "w") as f:
        f["x"] = 1
    with pytest.raises(CheckpointError, match="not a capelastic"):
        nh50.evolve(Oh=1.0, length=10.0, n=16, restart=foreign, output=None, t_end=1.0)
    good = tmp_path / "good.h5"
    nh50.evolve(Oh=1.0, length=10.0, n=16, output=good, t_end=1.0)
    with pytest.raises(CheckpointError, match="alpha"):
        ce.SlenderModel(ce.NeoHookean(), 40.0).evolve(Oh=1.0, length=10.0, n=16, restart=good, output=None,
                                                      t_end=2.0)
    with pytest.raises(CheckpointError, match="material"):
        ce.SlenderModel(ce.Gent(Jm=10.0), 50.0).evolve(Oh=1.0, length=10.0, n=16, restart=good, output=None,
                                                       t_end=2.0)
    with pytest.raises(CheckpointError, match="n"):
        nh50.evolve(Oh=1.0, length=10.0, n=32, restart=good, output=None, t_end=2.0)
    with h5py.File(good, "a") as f:
        del f["checkpoint/y_prev"]
    with pytest.raises(CheckpointError, match="corrupt"):
        nh50.evolve(Oh=1.0, length=10.0, n=16, restart=good, output=None, t_end=2.0)


def test_selected_state_reached_by_dynamics(nh50, steady50):
    pytest.importorskip("capelastic.solvers.slender.selection")
    fm, r = steady50
    sel = nh50.selected_state(1.0)
    r2 = nh50.evolve(Oh=1.0, length=fm.wavelength, n=128, mode=1, amplitude=0.01, output=None)
    for name in ("h_min", "h_max"):
        e1, e2 = getattr(r, name) - getattr(sel, name), getattr(r2, name) - getattr(sel, name)
        assert abs(e2) < 2e-4 * getattr(sel, name)
        assert 3.5 < e1 / e2 < 4.5  # second-order convergence of the time-stepped state to it
        # Richardson-extrapolated dynamics and the selected equilibrium agree far below the grid error
        assert getattr(r2, name) + (getattr(r2, name) - getattr(r, name)) / 3 == pytest.approx(
            getattr(sel, name), rel=2e-6)


# --------------------------------------------------------------------------- CLI
def test_cli_fastest_mode_and_evolve(capsys, tmp_path):
    from capelastic.cli import main

    assert main(["fastest-mode", "--alpha", "10", "--Oh", "1", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["q"] == pytest.approx(math.sqrt(1 - 0.6) / math.sqrt(2 + 3 * math.sqrt(2)), rel=1e-14)
    assert d["onset"] == pytest.approx(6.0)
    assert main(["fastest-mode", "--alpha", "5", "--Oh", "1", "--json"]) == 2
    capsys.readouterr()
    out = tmp_path / "cli.h5"
    assert main(["evolve", "--alpha", "50", "--Oh", "1", "--length", "16", "--n", "32", "--t-end", "5",
                 "-o", str(out), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["status"] == "t_end" and d["t"] == 5.0 and out.exists()
    assert main(["evolve", "--alpha", "50", "--Oh", "-1", "--length", "16", "-o", str(out), "--json"]) == 2


def test_example_fig1_quick(tmp_path):
    import runpy
    from pathlib import Path

    pytest.importorskip("matplotlib")
    out = tmp_path / "fig1.png"
    g = runpy.run_path(str(Path(__file__).parents[1] / "examples" / "fig1_final_profiles.py"), run_name="not_main")
    res = g["main"](str(out), quick=True)
    assert out.exists()
    # softer threads thin more: the string of alpha = 500 is thinner than that of alpha = 10
    assert res[500.0].h_min < 0.5 * res[10.0].h_min
    for r in res.values():
        assert abs(r.volume[-1] - r.volume[0]) < 1e-11 * r.volume[0]


def test_killed_run_resumes_exactly(tmp_path):
    """SIGKILL between checkpoints (50 steps after the last one): the resumed run is bit-identical."""
    import os
    import signal
    import subprocess
    import sys
    import textwrap

    if not hasattr(signal, "SIGKILL"):
        pytest.skip("needs SIGKILL")
    path = tmp_path / "killed.h5"
    kw = dict(Oh=1.0, length=16.0, n=48, mode=1, amplitude=0.01, t_end=120.0, checkpoint_every=50)
    code = textwrap.dedent(f"""
        import os, signal
        import capelastic as ce
        from capelastic.solvers.slender import timestepping as TS
        orig, calls = TS._write_checkpoint, [0]
        def wrapped(*a, **k):
            calls[0] += 1
            if calls[0] == 3:
                os.kill(os.getpid(), signal.SIGKILL)
            return orig(*a, **k)
        TS._write_checkpoint = wrapped
        ce.SlenderModel(ce.NeoHookean(), 50.0).evolve(output={str(path)!r}, **{kw!r})
    """)
    p = subprocess.run([sys.executable, "-c", code], env=dict(os.environ), capture_output=True)
    assert p.returncode == -signal.SIGKILL, p.stderr.decode()[-2000:]
    m = ce.SlenderModel(ce.NeoHookean(), 50.0)
    res = m.evolve(output=path, restart=path, **kw)
    full = m.evolve(output=tmp_path / "full.h5", **kw)
    assert np.array_equal(res.h, full.h) and np.array_equal(res.v, full.v)
    assert np.array_equal(res.t, full.t) and np.array_equal(res.energy, full.energy)


@pytest.mark.parametrize("material,alpha", [(ce.Gent(Jm=10.0), 30.0), (ce.MooneyRivlin(ratio=0.5), 40.0)])
def test_other_materials_invariants_and_growth(material, alpha):
    m = ce.SlenderModel(material, alpha, prestretch=1.2)
    fm = m.fastest_mode(1.0)
    r = m.evolve(Oh=1.0, length=fm.wavelength, n=48, mode=1, amplitude=1e-6, t_end=40.0, snapshot_dt=5.0,
                 rtol=1e-9, atol=1e-15, steady_tol=1e-30, output=None)
    hb2 = m.base_radius**2
    assert r.volume[0] == pytest.approx(hb2 * fm.wavelength, rel=1e-14)
    assert np.abs(r.volume - r.volume[0]).max() < 50 * EPS * r.volume[0] * math.sqrt(r.t.size)
    E = r.energy
    assert np.all(np.diff(E) <= 16 * EPS * np.abs(E).max())
    amp = np.array([np.abs(np.mean(hh**2 * np.exp(-2j * np.pi * r.z / fm.wavelength))) for hh in r.snapshot_h])
    sel = r.snapshot_t >= 25
    rate = np.polyfit(r.snapshot_t[sel], np.log(amp[sel]), 1)[0]
    assert rate == pytest.approx(fm.omega, rel=1e-3)
