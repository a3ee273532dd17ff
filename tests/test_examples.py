"""The paper-figure examples run (quick paths) and their headline numbers obey the physics.

Every check is against an independent route: hand-written uniform-state formulas
(``eq_P``, ``eq_T``, the spinodal alpha_s = (h w'' - w')/2) for each law, closed forms
(alpha_c = sqrt(32), h_c = 2^(-1/6), onset alpha = 6, ``eq:star``, ``eq:selection``,
``bead_asymp``, ``la_asmp``, ``h_th``), the locking radius of Gent from I1 - 3 = Jm, the pressure
balance at a bead's top (sphericity), and volume conservation of the selected state.
"""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

import capelastic as ce

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def load(name):
    spec = importlib.util.spec_from_file_location(f"example_{name}", EXAMPLES / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def run(name, tmp_path_factory):
    out = tmp_path_factory.mktemp(name) / f"{name}.png"
    res = load(name).main(out=str(out), quick=True)
    assert out.stat().st_size > 10_000  # a real PNG was written
    return res


# ----------------------------------------------------------------------------------------------
# Hand-written slender uniform states, independent of the sympy/numba pipeline.
# lambda = 1/h^2, I1 = h^-4 + 2 h^2, I2 = 2 h^-2 + h^4, w = h^2 W, E = (w + 3h^2/2)/alpha,
# P = 1/h + w'/(2 h alpha) + 3/(2 alpha)  (eq_P),  T_u = h + (w - h w'/2)/alpha  (eq_T).
def law(material):
    """(W, W_1, W_2) as functions of (I1, I2) for the built-in laws."""
    if isinstance(material, ce.Gent):
        Jm = material.Jm
        return (lambda I1, I2: -(Jm / 2) * np.log1p(-(I1 - 3) / Jm),
                lambda I1, I2: 0.5 / (1 - (I1 - 3) / Jm), lambda I1, I2: 0.0 * I1)
    if isinstance(material, ce.MooneyRivlin):
        r = material.ratio
        return (lambda I1, I2: ((I1 - 3) + r * (I2 - 3)) / (2 * (1 + r)),
                lambda I1, I2: 0.5 / (1 + r) + 0.0 * I1, lambda I1, I2: 0.5 * r / (1 + r) + 0.0 * I1)
    assert isinstance(material, ce.NeoHookean)
    return lambda I1, I2: (I1 - 3) / 2, lambda I1, I2: 0.5 + 0.0 * I1, lambda I1, I2: 0.0 * I1


def w_and_dw(material, h):
    W, W1, W2 = law(material)
    h = np.asarray(h, dtype=float)
    I1, I2 = h**-4 + 2 * h**2, 2 * h**-2 + h**4
    dI1, dI2 = -4 * h**-5 + 4 * h, -4 * h**-3 + 4 * h**3
    return h**2 * W(I1, I2), 2 * h * W(I1, I2) + h**2 * (W1(I1, I2) * dI1 + W2(I1, I2) * dI2)


def P_hand(material, alpha, h):
    _, dw = w_and_dw(material, h)
    return 1 / h + dw / (2 * h * alpha) + 3 / (2 * alpha)


def T_hand(material, alpha, h):
    w, dw = w_and_dw(material, h)
    return h + (w - h * dw / 2) / alpha


def alpha_s_hand(material, h, d=1e-5):
    """Spinodal (h w'' - w')/2, w'' by a central difference of the analytic w'."""
    ddw = (w_and_dw(material, h * (1 + d))[1] - w_and_dw(material, h * (1 - d))[1]) / (2 * h * d)
    return (h * ddw - w_and_dw(material, h)[1]) / 2


def q_star(alpha, Oh):
    """eq:star (neo-Hookean, unstretched)."""
    return math.sqrt(1 - 6 / alpha) / math.sqrt(2 + 3 * math.sqrt(2) * Oh)


def h_lock(Jm):
    """Axial locking radius of Gent: I1 - 3 = Jm with lambda = 1/h^2 (h < 1)."""
    return brentq(lambda h: h**-4 + 2 * h**2 - 3 - Jm, 0.05, 1.0, xtol=1e-15, rtol=1e-15)


NH = ce.NeoHookean()


# ---------------------------------------------------------------------------------------------- coexistence_diagram
@pytest.fixture(scope="module")
def coas(tmp_path_factory):
    return run("coexistence_diagram", tmp_path_factory)


def test_coexistence_diagram_pairs_satisfy_eq_P_eq_T(coas):
    materials = load("coexistence_diagram").MATERIALS
    assert set(coas) == set(materials)
    for label, (material, _) in materials.items():
        r = coas[label]
        a, h1, h2 = r["alpha"], r["h1"], r["h2"]
        assert a[-1] == pytest.approx(1e4) and np.all(h1 < h2)
        for h in (h1, h2):
            np.testing.assert_allclose(P_hand(material, a, h), r["pbar"], rtol=1e-10, err_msg=label)
            np.testing.assert_allclose(T_hand(material, a, h), r["Tbar"], rtol=1e-10, err_msg=label)
        # the branches open out of the critical point: h1 falls and h2 rises with alpha
        assert np.all(np.diff(h1) < 0) and np.all(np.diff(h2) > 0)
        assert h1[0] < r["h_c"] < h2[0]


def test_coexistence_diagram_critical_points(coas):
    materials = load("coexistence_diagram").MATERIALS
    nh = coas["neo-Hookean"]
    assert nh["alpha_c"] == pytest.approx(math.sqrt(32), rel=1e-10)
    assert nh["h_c"] == pytest.approx(2 ** (-1 / 6), rel=1e-7)
    for label, (material, _) in materials.items():
        r = coas[label]
        # the critical point is the minimum of the hand-written spinodal alpha_s(h)
        assert alpha_s_hand(material, r["h_c"]) == pytest.approx(r["alpha_c"], rel=1e-7), label
        for f in (0.98, 1.02):
            assert alpha_s_hand(material, f * r["h_c"]) > r["alpha_c"], label
    # finite extensibility raises alpha_c, more so for smaller Jm; the I2 term lowers it
    ac = [coas[f"Gent Jm={j}"]["alpha_c"] for j in (10, 30, 100)]
    assert ac[0] > ac[1] > ac[2] > nh["alpha_c"]
    assert coas["Mooney-Rivlin 0.5"]["alpha_c"] < nh["alpha_c"]


def test_coexistence_diagram_large_alpha_asymptotes(coas):
    nh = coas["neo-Hookean"]
    a, h1, h2 = nh["alpha"][-1], nh["h1"][-1], nh["h2"][-1]
    # la_asmp with its first correction 2^(-1/3) alpha^(-2/3) (both branches)
    corr = 2 ** (-1 / 3) * a ** (-2 / 3)
    assert (h1 * (2 * a) ** (1 / 3) - 1) / corr == pytest.approx(1.0, abs=0.01)
    assert (1 - h2 / a ** (1 / 3)) / corr == pytest.approx(1.0, abs=0.01)
    # Gent: the string saturates at the axial locking radius, the cylinder below the radial one
    for Jm in (10, 30, 100):
        g = coas[f"Gent Jm={Jm}"]
        lo, hi = g["locking"]
        assert lo == pytest.approx(h_lock(Jm), rel=1e-12)
        assert lo < g["h1"][-1] < lo * 1.01
        assert g["h2"][-1] < hi
        assert g["h1"][-1] > 3 * (2 * a) ** (-1 / 3)  # far from the neo-Hookean thinning


# ---------------------------------------------------------------------------------------------- fig2a
@pytest.fixture(scope="module")
def fronts(tmp_path_factory):
    return run("fig2a_coas_profiles", tmp_path_factory)


def test_fig2a_fronts_join_the_coas_pair(fronts):
    assert sorted(fronts) == [10.08, 102.0, 997.0]
    for alpha, r in fronts.items():
        for h in (r["h1"], r["h2"]):
            assert P_hand(NH, alpha, h) == pytest.approx(r["pbar"], rel=1e-10)
            assert T_hand(NH, alpha, h) == pytest.approx(r["Tbar"], rel=1e-10)
        f = r["profile"]
        far = f.h([-1e3, 1e3])
        assert far[0] == pytest.approx(r["h1"], rel=1e-9) and far[1] == pytest.approx(r["h2"], rel=1e-9)
        assert f.h([0.0])[0] == pytest.approx((r["h1"] + r["h2"]) / 2, rel=1e-10)
        # the Beltrami integral T (nd_T) is constant along the front
        z = np.linspace(-30, 30, 301)
        np.testing.assert_allclose(f.T(z), r["Tbar"], rtol=1e-10)
        assert r["width_10_90"] > 0 and r["max_slope"] > 0
    # towards the critical point the transition is smoother: wider relative to its height
    w = [fronts[a]["width_slope"] for a in (10.08, 102.0, 997.0)]
    assert w[0] > w[1] > w[2]


# ---------------------------------------------------------------------------------------------- fig2b
@pytest.fixture(scope="module")
def beads(tmp_path_factory):
    return run("fig2b_boas_family", tmp_path_factory)


def test_fig2b_bead_family(beads):
    a = beads["alpha"]
    assert a == 997.0
    assert P_hand(NH, a, beads["h1"]) == pytest.approx(beads["pbar_coas"], rel=1e-10)
    assert P_hand(NH, a, beads["h2"]) == pytest.approx(beads["pbar_coas"], rel=1e-10)
    bs = beads["beads"]
    assert len(bs) >= 3
    p = np.array([b["pbar"] for b in bs])
    R = np.array([b["h_max"] for b in bs])
    assert np.all(np.diff(p) > 0) and np.all(np.diff(R) < 0)      # more pressure, smaller beads
    assert np.all(p > beads["pbar_coas"]) and np.all(p < beads["pbar_max"])
    for b in bs:
        # the string is the thin uniform state of the same pressure and carries the tension
        h_th = brentq(lambda h: P_hand(NH, a, h) - b["pbar"], 0.02, 0.2, xtol=1e-15)
        assert b["h_min"] == pytest.approx(h_th, rel=1e-9)
        assert b["Tbar"] == pytest.approx(T_hand(NH, a, h_th), rel=1e-9)
        # ... and is universal: h_th ~ (2 alpha)^(-1/3)  (eq. h_th)
        assert b["h_min"] == pytest.approx((2 * a) ** (-1 / 3), rel=0.06)
        # pressure balance at the top: pbar = kappa + P_el(h_max), kappa = 2 sphericity / h_max
        Rm = b["h_max"]
        assert b["sphericity"] == pytest.approx((b["pbar"] - P_hand(NH, a, Rm) + 1 / Rm) * Rm / 2, abs=1e-9)
        assert 0.5 <= b["sphericity"] <= 1.0
        assert Rm < beads["h2"]
    # just above coexistence the bead is the COAS cylinder (sphericity 1/2) ...
    assert bs[0]["h_max"] == pytest.approx(beads["h2"], rel=1e-3)
    assert bs[0]["sphericity"] == pytest.approx(0.5, abs=1e-3)
    # ... small beads are spheres of radius 2/pbar
    small = [b for b in bs if b["sphericity"] > 0.9]
    assert small
    for b in small:
        assert b["pbar"] * b["h_max"] / 2 == pytest.approx(1.0, abs=0.1)


# ---------------------------------------------------------------------------------------------- fig3
@pytest.fixture(scope="module")
def fig3(tmp_path_factory):
    return run("fig3_phase_map", tmp_path_factory)


def test_fig3_phase_map_numbers(fig3):
    assert fig3["alpha_c"] == pytest.approx(math.sqrt(32), rel=1e-10)
    assert fig3["h_c"] == pytest.approx(2 ** (-1 / 6), rel=1e-7)
    # onset: alpha_s(1) = 2 + 4 = 6 for the unstretched neo-Hookean cylinder
    assert fig3["onset"] == pytest.approx(alpha_s_hand(NH, 1.0), rel=1e-8)
    assert fig3["onset"] == pytest.approx(6.0, rel=1e-12)
    h1, h2 = fig3["onset_pair"]
    assert P_hand(NH, 6.0, h1) == pytest.approx(P_hand(NH, 6.0, h2), rel=1e-10)
    assert T_hand(NH, 6.0, h1) == pytest.approx(T_hand(NH, 6.0, h2), rel=1e-10)
    Oh = fig3["Oh"]
    assert fig3["bead_asymptote"] == pytest.approx((2 + 3 * math.sqrt(2) * Oh) ** (1 / 6) * (1.5 * math.pi) ** (1 / 3),
                                                   rel=1e-12)
    a = fig3["sel_alpha"]
    np.testing.assert_allclose(fig3["sel_wavelength"], [2 * math.pi / q_star(x, Oh) for x in a], rtol=1e-12)
    # selected states start at the COAS pair of the onset ...
    assert fig3["sel_h_min"][0] == pytest.approx(h1, rel=0.01)
    assert fig3["sel_h_max"][0] == pytest.approx(h2, rel=0.01)
    # ... and at alpha = 1000 follow the string h1 and the bead of eq:selection
    assert a[-1] == fig3["coas_alpha"][-1] == 1000.0
    assert fig3["sel_h_min"][-1] == pytest.approx(fig3["coas_h1"][-1], rel=0.03)
    R_sel = (1.5 * math.pi * math.sqrt((2 + 3 * math.sqrt(2) * Oh) / (1 - 6 / a[-1]))) ** (1 / 3)
    assert fig3["sel_h_max"][-1] == pytest.approx(R_sel, rel=0.05)
    # the selected bead stays below the COAS cylinder of the same alpha
    h2 = np.array([ce.SlenderModel(NH, alpha=x).coexistence().h2 for x in a])
    assert np.all(fig3["sel_h_max"] <= h2 * (1 + 1e-12))  # equal near onset: a COAS plateau
    # BOAS band: between string and cylinder
    ok = np.isfinite(fig3["boas_R_lo"])
    assert ok.sum() >= 2 and np.all(fig3["boas_R_lo"][ok] < fig3["boas_R_hi"][ok])
    assert len(fig3["dyn_alpha"]) == 0  # quick: no time-stepped markers


# ---------------------------------------------------------------------------------------------- fig5
@pytest.fixture(scope="module")
def fig5(tmp_path_factory):
    return run("fig5_selected_profiles", tmp_path_factory)


def test_fig5_selected_profiles(fig5):
    assert len(fig5) >= 2
    for alpha, r in fig5.items():
        lam = 2 * math.pi / q_star(alpha, 1.0)
        assert r["wavelength"] == pytest.approx(lam, rel=1e-12)
        # the cylinder's volume, pi h0^2 lambda*, per period (volume unit pi h0^3)
        assert r["volume"] == pytest.approx(lam, rel=1e-10)
        p = r["profile"]
        assert p.volume_between(0.0, p.wavelength, n=3200) == pytest.approx(lam, rel=1e-9)
        assert p.h([0.0])[0] == pytest.approx(r["h_min"], rel=1e-12)
        # the string follows the COAS thread; the bead is below the COAS cylinder
        co = ce.SlenderModel(NH, alpha=alpha).coexistence()
        assert r["h_min"] == pytest.approx(co.h1, rel=0.03)
        assert r["h_max"] < co.h2
        # uniform thread of the same pressure as the string; pressure balance at the top
        assert r["sphericity"] == pytest.approx((r["pbar"] - P_hand(NH, alpha, r["h_max"]) + 1 / r["h_max"])
                                                * r["h_max"] / 2, abs=1e-9)
    # the full axisymmetric states (quick: alpha = 10): exact statements only, never slender numbers
    full = {a: r["full"] for a, r in fig5.items() if "full" in r}
    assert full
    for alpha, f in full.items():
        assert f.error_estimate <= f.tolerance <= 1e-8
        assert abs(f.volume - f.wavelength) < 1e-12 * f.wavelength  # the cylinder's volume
        z = np.linspace(0, f.wavelength, 17)
        assert np.max(np.abs(f.tension(z) - f.Tbar)) <= f.error_estimate + 1e-12
        assert f.wavelength == pytest.approx(2 * math.pi / f.q, rel=1e-14)
        assert set(fig5[alpha]["differences"]) == {"r_min/h_min", "r_max/h_max", "Tbar/Tbar", "Kbar/pbar"}
    alphas = sorted(fig5)
    s = [fig5[a]["sphericity"] for a in alphas]
    assert np.all(np.diff(s) > 0)          # COAS-like at alpha = 10, bead-like at large alpha
    assert s[0] < 0.6 < s[-1]


# ---------------------------------------------------------------------------------------------- Gent
@pytest.fixture(scope="module")
def gent(tmp_path_factory):
    return run("gent_phase_map", tmp_path_factory)


def test_gent_phase_map_saturates_at_locking(gent):
    mod = load("gent_phase_map")
    nh, g = gent["neo-Hookean"], gent[f"Gent Jm={mod.JM:g}"]
    material = mod.MATERIALS[f"Gent Jm={mod.JM:g}"]
    assert nh["alpha_c"] == pytest.approx(math.sqrt(32), rel=1e-10)
    assert g["alpha_c"] > nh["alpha_c"] and g["h_c"] > nh["h_c"]
    assert alpha_s_hand(material, g["h_c"]) == pytest.approx(g["alpha_c"], rel=1e-7)
    # both lose stability of the unstretched cylinder at alpha_s(1) = 6
    assert g["onset"] == pytest.approx(6.0, rel=1e-10) and nh["onset"] == pytest.approx(6.0, rel=1e-10)
    lo = h_lock(mod.JM)
    assert g["locking"][0] == pytest.approx(lo, rel=1e-12)
    a = g["coas_alpha"][-1]
    assert a == nh["coas_alpha"][-1] == 1000.0
    # COAS pairs of the Gent map solve the hand-written Gent eq_P/eq_T
    aa, h1, h2 = g["coas_alpha"][1:], g["coas_h1"][1:], g["coas_h2"][1:]
    np.testing.assert_allclose(P_hand(material, aa, h1), P_hand(material, aa, h2), rtol=1e-10)
    np.testing.assert_allclose(T_hand(material, aa, h1), T_hand(material, aa, h2), rtol=1e-10)
    # neo-Hookean thins as (2 alpha)^(-1/3); Gent saturates just above the locking radius
    assert nh["coas_h1"][-1] == pytest.approx((2 * a) ** (-1 / 3), rel=0.02)
    assert lo < g["coas_h1"][-1] < 1.01 * lo
    assert np.all(g["sel_h_min"] > lo)
    assert g["sel_h_min"][-1] == pytest.approx(g["coas_h1"][-1], rel=0.03)
    assert g["coas_h2"][-1] < g["locking"][1]


# ---------------------------------------------------------------------------------------------- 2D fields
def test_axisymmetric_fields(tmp_path_factory):
    res = run("axisymmetric_fields", tmp_path_factory)
    s, f = res["state"], res["fields"]
    # the plot grid includes the axis, the surface and both mirror planes
    assert np.all(f["r"][0] == 0.0) and np.allclose(f["r"][-1, [0, -1]], [s.r_max, s.r_min], atol=1e-12)
    assert f["z"][0, 0] == 0.0 and abs(f["z"][0, -1] - s.wavelength / 2) < 1e-12
    # the pressure on the axis agrees with the state's own interpolation at the two planes
    assert f["p"][0, 0] == pytest.approx(s.p_axis_bead, rel=1e-12)
    assert f["p"][0, -1] == pytest.approx(s.p_axis_neck, rel=1e-12)
    # incompressible to the discretisation error between the constraint points
    assert res["max_J_error"] < 1e-3
    # the thread is stretched, the bead compressed axially (z_Z < 1 at the bead centre's axis)
    assert f["stretch_z"][0, -1] > 1 > f["stretch_z"][0, 0]


def test_fig3_full_markers(tmp_path):
    """The --full path of the phase-map example (one alpha here): full selected states as markers."""
    mod = load("fig3_phase_map")
    mod.FULL_ALPHA = (10.0,)
    res = mod.main(out=str(tmp_path / "f.png"), quick=True, full=True)
    assert (tmp_path / "f.png").stat().st_size > 10_000
    assert list(res["full_alpha"]) == [10.0] and res["full_r_min"][0] < 1 < res["full_r_max"][0]


def test_fig1_full_dynamics(tmp_path_factory):
    """The quick path (alpha = 10): the full dynamics ends at the full periodic equilibrium of the
    same period (Newton, an independent route) to its tolerance, not at the slender state."""
    res = run("fig1_full_dynamics", tmp_path_factory)[10.0]
    r, eq, sl = res["run"], res["eq"], res["slender"]
    assert r.status == "steady"
    assert abs(r.final_r_min - eq.r_min) < 1e-4 and abs(r.final_r_max - eq.r_max) < 1e-4
    assert abs(r.final_r_max - sl.h_max) > abs(r.final_r_max - eq.r_max)
    assert np.abs(r.volume - res["L"]).max() < 1e-10 * res["L"]


def test_full_dynamics_domains(tmp_path_factory):
    """The quick path: the clamped domain holds h = h0 at its ends and the volume 2L; the full period
    from a random start without symmetry keeps its volume L and is not symmetric."""
    res = run("full_dynamics_domains", tmp_path_factory)
    paper, full, L = res["paper"], res["full"], res["L"]
    assert paper.status == "t_end" and np.abs(paper.snapshot_h[:, -1] - 1.0).max() < 1e-13
    assert np.abs(paper.volume - 24.0).max() < 1e-10 * 24.0
    assert np.abs(full.volume - L).max() < 1e-10 * L
    assert np.abs(full.h - full.h[::-1]).max() > 1e-3 and full.final_r_max > 1.0 > full.final_r_min
    assert np.abs(full.snapshot_h[:, 0] - full.snapshot_h[:, -1]).max() < 1e-10  # z = 0 and L: one point


def test_long_periodic_thread(tmp_path_factory):
    """The quick path (alpha = 10, two wavelengths, whole period on elements): volume L, z = 0 and
    z = L one point, not mirror-symmetric, the perturbation has grown (the instability: measured
    from a range of 0.05 to 0.29 at t = 60); a second call reads the finished file back."""
    out = tmp_path_factory.mktemp("long_periodic_thread") / "long_periodic_thread.png"
    mod = load("long_periodic_thread")
    res = mod.main(out=str(out), quick=True)
    r, L = res["run"], res["L"]
    assert out.stat().st_size > 10_000
    assert r.status == "t_end" and r.params["basis"] == "elements" and r.params["symmetric"] is False
    assert np.abs(r.volume - L).max() < 1e-10 * L
    assert abs(r.h[0] - r.h[-1]) < 1e-10 and np.abs(r.h - r.h[::-1]).max() > 1e-3
    h0 = r.snapshot_h[0]
    assert r.final_r_max - r.final_r_min > 4 * (h0.max() - h0.min()) and res["beads"] >= 1
    again = mod.main(out=str(out), quick=True)["run"]
    assert np.array_equal(again.h, r.h) and again.path == str(out.with_name("long_periodic_thread_alpha10.h5"))


def test_fig1_paper_domain(tmp_path_factory):
    """The quick path (L = 20, alpha = 10, spectral elements): the clamp holds h = h0, the volume is
    2L, the energy decays, the thread has formed; a second call reads the finished file back."""
    out = tmp_path_factory.mktemp("fig1_paper_domain") / "fig1_paper_domain.png"
    mod = load("fig1_paper_domain")
    r = mod.main(out=str(out), quick=True)["runs"][10.0]
    assert out.stat().st_size > 10_000
    assert r.status == "t_end" and r.params["basis"] == "elements" and r.params["boundary"] == "paper"
    assert np.abs(r.snapshot_h[:, -1] - 1.0).max() < 1e-13
    assert np.abs(r.volume - 40.0).max() < 1e-10 * 40.0
    E = r.energy
    assert np.all(np.diff(E) <= 1e-9 * np.abs(E).max()) and E[-1] < E[0]
    assert r.final_r_min < 0.9 < 1.1 < r.final_r_max
    again = mod.main(out=str(out), quick=True)["runs"][10.0]
    assert np.array_equal(again.h, r.h) and again.path == str(out.with_name("fig1_paper_domain_alpha10.h5"))
    # a run stopped by its wall time, and a file left by an interrupted run, resume to the same end
    import h5py

    part = out.with_name("part.h5")
    first = mod.run_alpha(10.0, part, quick=True, wall_time=0.5)
    assert first.status == "wall_time"
    with h5py.File(part, "a") as f:  # what a killed run leaves: no final attributes
        del f.attrs["error_estimate"]
    with pytest.raises(ce.CheckpointError):
        ce.read_result(part)
    res = mod.run_alpha(10.0, part, quick=True)
    assert res.status == "t_end" and np.array_equal(res.h, r.h)


def test_fig1_paper_domain_draws_a_failed_run(tmp_path, fail_step):
    """A run whose step fails does not end the figure: its file records the last accepted state
    (status "failed"), which is drawn as not finished, and a second call reads it back."""
    out = tmp_path / "fig1_paper_domain.png"
    mod = load("fig1_paper_domain")
    restore = fail_step("advance", 4)
    r = mod.main(out=str(out), quick=True)["runs"][10.0]
    restore()
    assert out.stat().st_size > 10_000 and r.status == "failed" and 0 < r.t[-1] < 100.0
    assert "step size underflow" in r.stats["failure"]
    again = mod.run_alpha(10.0, out.with_name("fig1_paper_domain_alpha10.h5"), quick=True)
    assert again.status == "failed" and np.array_equal(again.h, r.h)
