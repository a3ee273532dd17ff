r"""Equilibrium profiles of the slender model ("equilibrium shooting" by quadrature).

The tension first integral ``nd_T`` gives the slope as a function of the radius,

.. math:: h'^2 = f(h) = \frac{F\,(2h + D)}{D^2}, \qquad F(h) = 2h - \bar T + E(h) - \bar p h^2,
          \qquad D = 2h - F = \frac{2h}{\sqrt{1+h'^2}},

so a profile is the quadrature :math:`z(h) = \int \mathrm dh/\sqrt{f}` between turning points
(roots of F).  The critical points of F are the uniform states of the same pressure,
:math:`F'(h) = 2h\,(P(h) - \bar p)`, and :math:`F(c) = T_u(c) - \bar T` there.  Three kinds of ends
occur and each is removed analytically (see ``_profile_template.py``):

* a simple root (turning point of a bead or periodic state): :math:`h = r \pm s^2`;
* a double root (COAS plateau, BOAS thread of a solitary bead): ``F = y^2`` with
  :math:`y = (h - c)\sqrt{M(h)}`, :math:`M` the Taylor remainder of F, and :math:`v = \log y`:
  z is linear in v far from the bead and the exponential approach is exact;
* a near-double root (a long thread, :math:`\epsilon = \bar T - T_u(c)` tiny): the same map with
  :math:`F = y^2 - \epsilon` and :math:`v = \log(y + \sqrt{y^2 - \epsilon})`; :math:`\epsilon` is
  carried as :math:`\log\epsilon`, so exponentially long threads are represented exactly.

Between the ends, Chebyshev panels in the adapted variable carry :math:`h`, :math:`\mathrm dz/\mathrm dt`,
:math:`z` and the volume; :math:`h(z)` is found by safeguarded Newton on the integrated series.  No
ODE is integrated, so there is no error growth at the saddle points of the profile equation.
"""

from __future__ import annotations

import math
import numpy as np

from ...errors import AdmissibilityError, ConvergenceError, NoSolutionError
from ...validation import real_number
from ...models import SlenderModel
from ...numerics import quadrature as Q
from ...results.profile import Profile

#: Default Chebyshev nodes per panel and Gauss-Legendre nodes of the Taylor-remainder integrals.
N_CHEB = 24
N_GAUSS = 20
#: Span in v = log y of the graded panels at a plateau: beyond it dz/dv is constant to e^-40.
V_SPAN = 40.0
#: First panel length and growth factor of the graded cluster panels (in the log variable).
PANEL_FIRST = 0.25
PANEL_GROWTH = 2.0
#: A plateau's tail panel (in x = |h - c|) starts TAIL_XI below the graded panels' top in log x, and
#: no farther than TAIL_FRACTION times the distance from c to a singular radius of W.
TAIL_XI = 2.0
TAIL_FRACTION = 0.25

_GL: dict[int, tuple[np.ndarray, np.ndarray]] = {}
_QD: dict = {}


def _gauss(k: int):
    if k not in _GL:
        _GL[k] = np.polynomial.legendre.leggauss(k)
    return _GL[k]


def quad_data(model: SlenderModel, k: int) -> np.ndarray:
    """[K, s_lo, s_hi, nodes, weights]: a Gauss-Legendre rule plus the singular radii of the elastic
    energy (h = 0 and the material's locking radii), towards which the Taylor-remainder integrals
    grade their panels."""
    key = (model.structure_key, tuple(model.par[1:]), int(k))  # alpha-independent
    qd = _QD.get(key)
    if qd is None:
        gx, gw = _gauss(k)
        if model.material.domain_expr() is not None:
            lo, hi = model.admissible_range()
        else:
            # a law without domain() may still lock (a log, a pole, a root in W): the edges of its
            # scan range are those radii, located to round-off (H_MIN, H_MAX: no edge)
            from ...models.slender import H_MAX, H_MIN

            lo, hi = model.scan_range()
            lo = lo if lo > H_MIN else 0.0
            hi = hi if hi < H_MAX else math.inf
        qd = _QD[key] = np.ascontiguousarray(np.concatenate([[k, max(lo, 0.0), hi], gx, gw]))
        if len(_QD) > 256:
            _QD.pop(next(iter(_QD)))
    return qd


def profile_table(model: SlenderModel) -> np.ndarray:
    """The model's profile kernels in the quadrature's layout (contract checked once)."""
    return model.kernel_table(Q.LAYOUT, "profile")


class End:
    """End of a monotone branch: a simple root ``r`` or a cluster at critical point ``c`` with
    ``ell = log(eps)`` (``-inf`` for a double root)."""

    __slots__ = ("kind", "anchor", "ell")

    def __init__(self, kind: str, anchor: float, ell: float = -math.inf):
        self.kind, self.anchor, self.ell = kind, float(anchor), float(ell)

    def __repr__(self):
        return f"End({self.kind!r}, {self.anchor!r}, ell={self.ell!r})"


def build_branch(model: SlenderModel, pbar: float, Tbar: float, lo: End, hi: End, *, n: int = N_CHEB,
                 n_gauss: int = N_GAUSS, theta: float = 0.35, vspan: float = V_SPAN) -> dict:
    """Panels of the rising branch from ``lo`` to ``hi`` (z increasing with h).

    Returns a dict of arrays (the data of :class:`~capelastic.results.profile.Profile`).
    """
    kt = profile_table(model)
    par = model.par
    qd = quad_data(model, n_gauss)
    a, b = lo.anchor, hi.anchor
    span = b - a
    hm = Q.root_F1(a + 1e-9 * span, b - 1e-9 * span, pbar, kt, par)
    if not math.isfinite(hm):
        raise NoSolutionError(f"(pbar={pbar!r}, Tbar={Tbar!r}): no maximum of h'^2 between {a:.6g} and {b:.6g}")
    specs = []  # (kind, prm[4], t0, t1, direction of z with t)
    ext_lo = np.zeros(8)
    ext_hi = np.zeros(8)

    def cluster_panels(c, sig, ell, h_edge):
        Mc = 0.5 * Q._F2(c, pbar, kt, par)
        if not Mc > 0:
            raise NoSolutionError(f"uniform state h={c!r} is not a minimum of F (F''={2 * Mc!r}): not a thread/plateau")
        slope = Q.cluster_slope(c, sig, pbar, kt, par)
        if ell == -math.inf:
            # double root: panels in xi = log|h - c| down to x_t, then one tail panel in x = |h - c|
            # where dz/dxi - G_c = O(x) is smooth (x_t well inside the distance to a singular radius)
            xi = math.log(abs(h_edge - c))
            d = min(c - qd[1], qd[2] - c)
            xi_t = min(xi - TAIL_XI, math.log(TAIL_FRACTION * d))
            edges = Q.panel_edges_cluster(xi_t, xi, vspan, PANEL_FIRST, PANEL_GROWTH)
            out = [(Q.PLATEAU, [c, sig, ell, 0.0], e0, e1) for e0, e1 in zip(edges[:-1], edges[1:])]
            out.insert(0, (Q.TAIL, [c, sig, slope, 0.0], 0.0, math.exp(edges[0])))
            return out, np.zeros(8)
        v_edge = Q.cluster_v(c, sig, ell, h_edge, pbar, kt, par, qd)
        v0 = 0.5 * ell if ell > -math.inf else -math.inf
        if not v_edge > v0:
            raise NoSolutionError(f"thread turning point beyond the panel edge (c={c!r}, log eps={ell!r})")
        edges = Q.panel_edges_cluster(v0, v_edge, vspan, PANEL_FIRST, PANEL_GROWTH)
        out = []
        for e0, e1 in zip(edges[:-1], edges[1:]):
            yg = Q._v_to_y(e1, ell)
            out.append((Q.CLUSTER, [c, sig, ell, yg / math.sqrt(Mc)], e0, e1))
        ext = np.array([1.0 if edges[0] > v0 else 0.0, c, sig, ell, edges[0], 0.0, slope, Mc])
        return out, ext

    # lower piece, sigma = +1: z increases with t in every panel
    if lo.kind == "simple":
        sm = math.sqrt(hm - a)
        specs += [(Q.SIMPLE, [a, 1.0, 0.0, 0.0], 0.0, 0.5 * sm, 1), (Q.SIMPLE, [a, 1.0, 0.0, 0.0], 0.5 * sm, sm, 1)]
    else:
        ha = a + theta * (hm - a)
        cp, ext_lo = cluster_panels(a, 1.0, lo.ell, ha)
        specs += [(kd, prm, t0, t1, 1) for kd, prm, t0, t1 in cp]
        hq = 0.5 * (ha + hm)
        specs += [(Q.PLAIN, [0.0] * 4, ha, hq, 1), (Q.PLAIN, [0.0] * 4, hq, hm, 1)]
    # upper piece, sigma = -1: ordered by increasing h, z decreases with t in s- and v-panels
    if hi.kind == "simple":
        sm = math.sqrt(b - hm)
        specs += [(Q.SIMPLE, [b, -1.0, 0.0, 0.0], 0.5 * sm, sm, -1), (Q.SIMPLE, [b, -1.0, 0.0, 0.0], 0.0, 0.5 * sm, -1)]
    else:
        hb = b - theta * (b - hm)
        hq = 0.5 * (hm + hb)
        specs += [(Q.PLAIN, [0.0] * 4, hm, hq, 1), (Q.PLAIN, [0.0] * 4, hq, hb, 1)]
        cp, ext_hi = cluster_panels(b, -1.0, hi.ell, hb)
        specs += [(kd, prm, t0, t1, -1) for kd, prm, t0, t1 in reversed(cp)]

    npan = len(specs)
    kinds = np.array([sp_[0] for sp_ in specs], dtype=np.int64)
    prm = np.array([sp_[1] for sp_ in specs], dtype=np.float64).reshape(npan, 4)
    tt = np.array([(sp_[2], sp_[3]) for sp_ in specs], dtype=np.float64).reshape(npan, 2)
    dirs = np.array([sp_[4] for sp_ in specs], dtype=np.int64)
    try:
        z0, V0, zlo, hend, ch, cz, cZ, cV, err, zrun, Vrun, bad = Q.assemble(kinds, prm, tt, dirs, n, pbar, Tbar, kt,
                                                                               par, qd)
    except (ZeroDivisionError, FloatingPointError) as exc:
        # an end so close to a double root (the spinodal pressure, the critical point) that a
        # Taylor remainder's leading coefficient vanishes in double precision
        raise ConvergenceError(
            f"(pbar={pbar!r}, Tbar={Tbar!r}): the profile's quadrature failed between h = {a:.12g} ({lo.kind}) and "
            f"h = {b:.12g} ({hi.kind}) ({type(exc).__name__}: {exc}): an end is a double root to within rounding "
            "(a pressure at the spinodal value, or alpha at the critical point); not resolvable in double precision",
            {"pbar": float(pbar), "Tbar": float(Tbar), "h_lo": a, "h_hi": b}) from None
    if bad >= 0:
        t0, t1 = tt[bad]
        raise NoSolutionError(
            f"(pbar={pbar!r}, Tbar={Tbar!r}): the profile leaves the physical range on [{t0:.6g}, {t1:.6g}] "
            "(h'^2 < 0 or an overhang, D <= 0)"
        )
    if lo.kind == "cluster":
        ext_lo[Q.EXT_Z] = z0[0]
    if hi.kind == "cluster":
        ext_hi[Q.EXT_Z] = zrun
    # z at the two ends of the branch (turning points; +-inf at double roots)
    z_lo = _end_z(lo, ext_lo, 0.0, -1)
    z_hi = _end_z(hi, ext_hi, zrun, 1)
    # volume of the flat extensions (h = c there to O(e^-40)); infinite at double roots
    if ext_lo[Q.EXT_ACTIVE] > 0.5:
        Vrun += ext_lo[Q.EXT_C] ** 2 * (ext_lo[Q.EXT_Z] - z_lo)
    if ext_hi[Q.EXT_ACTIVE] > 0.5:
        Vrun += ext_hi[Q.EXT_C] ** 2 * (z_hi - ext_hi[Q.EXT_Z])
    return dict(kinds=kinds, prm=prm, tt=tt, z0=z0, zlo=zlo, V0=V0, hend=hend, ch=ch, cz=cz, cZ=cZ, cV=cV,
                ext_lo=ext_lo, ext_hi=ext_hi, z_lo=z_lo, z_hi=z_hi, V_total=Vrun, h_m=hm, n=n,
                n_gauss=n_gauss, qd=qd, error_estimate=err, pbar=float(pbar), Tbar=float(Tbar),
                lo=(lo.kind, lo.anchor, lo.ell), hi=(hi.kind, hi.anchor, hi.ell))


def _end_z(end: End, ext, z_panel_end, side):
    if end.kind == "simple":
        return z_panel_end
    if end.ell == -math.inf:
        return side * math.inf  # a plateau: the rising branch starts at -inf, ends at +inf
    if ext[Q.EXT_ACTIVE] < 0.5:  # panels reach the turning point
        return z_panel_end
    v0 = 0.5 * end.ell
    return ext[Q.EXT_Z] + ext[Q.EXT_SLOPE] * (v0 - ext[Q.EXT_V])


# ------------------------------------------------------------------------------ public solvers
def coexistence_profile(model: SlenderModel, *, n: int = N_CHEB, n_gauss: int = N_GAUSS,
                        tol: float = 1e-10) -> Profile:
    r"""The COAS front: the heteroclinic profile from the thread :math:`h_1` to the cylinder :math:`h_2`.

    Both plateaus are double roots of :math:`h'^2` and are factored out exactly, so
    :math:`h(z)` is accurate to ~1e-13 including the exponential approach to the plateaus.
    The origin :math:`z = 0` is where :math:`h = (h_1 + h_2)/2`.
    """
    from .coexistence import coexistence

    co = coexistence(model)
    data = build_branch(model, co.pbar, co.Tbar, End("cluster", co.h1), End("cluster", co.h2), n=n, n_gauss=n_gauss)
    prof = Profile(model=model, kind="front", data=data)
    prof._shift(float(prof._z_of_rising(np.array([0.5 * (co.h1 + co.h2)]))[0]))
    _check_estimate(prof, tol, f"coexistence_profile at alpha={model.alpha!r}")
    return prof


def _thread_state(model: SlenderModel, pbar: float) -> float:
    """Thin stable uniform state with pressure pbar (the thread of a bead)."""
    from .coexistence import pressure_root, spinodal_radii

    hs1, hs2 = spinodal_radii(model)
    lo, _ = model.scan_range()
    P = model.uniform_pressure
    if not (P(lo) < pbar < P(hs1)):
        raise NoSolutionError(
            f"pbar={pbar!r} has no thread: the thin uniform branch spans {P(lo):.6g} < pbar < {P(hs1):.6g} at "
            f"alpha={model.alpha!r}"
        )
    return pressure_root(model, pbar, lo, hs1)


def bead(model: SlenderModel, pbar: float, *, n: int = N_CHEB, n_gauss: int = N_GAUSS, tol: float = 1e-10,
         near: float = 0.1) -> Profile:
    r"""A solitary bead on an infinite thread (homoclinic orbit; BOAS of the paper's Fig. 2b).

    The thread is the thin stable uniform state with :math:`P(h_{th}) = \bar p` and the tension is
    the thread's, :math:`\bar T = T_u(h_{th})`; the bead's top is the next root of F.  Beads exist
    for :math:`\bar p_{COAS} < \bar p < P(h_{s1})`: as :math:`\bar p \to \bar p_{COAS}` the bead
    grows into a long cylinder of radius :math:`h_2` (the saturation at :math:`\bar R\sim\alpha^{1/3}`),
    and for large :math:`\alpha` and moderate :math:`\bar p` it is a sphere of radius
    :math:`\approx 2/\bar p` on the thread :math:`(2\alpha)^{-1/3}` (``h_th``).  The bead's top is
    at :math:`z = 0`.  Near the coexistence pressure the top is a near-double root and is carried as
    a cluster (``near``: relative distance to the cylinder state).

    Raises
    ------
    ConvergenceError
        If the quadrature's error estimate exceeds ``tol``.
    """
    from .coexistence import coexistence, pressure_root

    pbar = real_number("pbar", pbar)
    if not math.isfinite(pbar):
        raise ValueError(f"pbar={pbar!r} must be finite")
    co = coexistence(model)
    hs1, hs2 = co.spinodal
    p_hi = float(model.uniform_pressure(hs1))
    if not co.pbar < pbar < p_hi:
        raise NoSolutionError(
            f"pbar={pbar!r}: a solitary bead exists for {co.pbar:.12g} < pbar < {p_hi:.12g} at alpha={model.alpha!r} "
            "(at the coexistence pressure it becomes an infinite cylinder; beyond P(h_s1) there is no thread)"
        )
    hth = _thread_state(model, pbar)
    Tb = float(model.uniform_tension(hth))
    kt = profile_table(model)
    # the cylinder-branch uniform state with the same pressure: F has a local minimum < 0 there
    hc3 = pressure_root(model, pbar, hs2, model.scan_range()[1])
    hm = Q.root_F1(hth + 1e-9 * (hc3 - hth), hs2, pbar, kt, model.par)
    b = Q.root_F(hm, hc3, pbar, Tb, kt, model.par)
    if not math.isfinite(b):
        raise NoSolutionError(f"pbar={pbar!r}: no bead top found between {hm:.6g} and {hc3:.6g}")
    model.check_radius(b, "bead radius")
    # close to the coexistence pressure the top is a near-double root next to the cylinder state hc3
    # (the bead is a long cylinder): carried as a cluster with eps = -F(hc3), log(eps) exact
    eps = -Q._F(hc3, pbar, Tb, kt, model.par)
    top = End("simple", b)
    if eps > 0 and abs(hc3 - b) < near * abs(hc3 - hm) and Q._F2(hc3, pbar, kt, model.par) > 0:
        top = End("cluster", hc3, math.log(eps))
    data = build_branch(model, pbar, Tb, End("cluster", hth), top, n=n, n_gauss=n_gauss)
    prof = Profile(model=model, kind="bead", data=data)
    prof._shift(data["z_hi"])
    _check_estimate(prof, tol, f"bead(pbar={pbar!r}) at alpha={model.alpha!r}")
    return prof


#: Conservation check of a returned profile: T(z), pbar(z) must equal Tbar, pbar to this many times
#: ``tol`` (relative to max(1, |Tbar|, |pbar|)); they are constant to ~1e-12 where the quadrature is right.
CONSERVATION_FACTOR = 100.0
_CHECK_POINTS = 8


def _check_estimate(prof, tol, what):
    """Refuse a profile whose quadrature error estimate exceeds the tolerance asked for, or whose
    first integrals are not constant along it.

    The estimate (trailing Chebyshev coefficients) can miss an error of the plateau panels: next to
    a locking radius (Gent Jm = 1e4 at alpha = 10^8.5, h2 within 6e-4 of locking) a front was off by
    5e-6 in z with an estimate of 5e-11.  T(z) and pbar(z) of ``nd_T``/``nd_P``, evaluated from the
    panels at the midpoints of the plateau panels (where that error lives), are an independent
    indicator of it.
    """
    from ...errors import ConvergenceError

    tol = float(tol)
    prof.data["tolerance"] = tol
    if not prof.error_estimate <= tol:
        raise ConvergenceError(f"{what}: the profile's error estimate {prof.error_estimate:.3g} exceeds tol={tol:g} "
                               "(raise n / n_gauss, or tol)", {"error_estimate": prof.error_estimate, "tol": tol})
    d = prof.data
    zl = np.asarray(d["zlo"], dtype=float)
    zr = np.append(zl[1:], np.inf)  # panel p spans [zlo[p], zlo[p + 1])
    sel = (np.asarray(d["kinds"]) == Q.PLATEAU) & np.isfinite(zl) & np.isfinite(zr)
    if not sel.any():
        return
    zm = 0.5 * (zl[sel] + zr[sel])
    if zm.size > _CHECK_POINTS:
        zm = zm[np.linspace(0, zm.size - 1, _CHECK_POINTS).round().astype(int)]
    zm = zm[(zm >= d["z_lo"]) & (zm <= d["z_hi"])] if prof.kind == "periodic" else zm
    if zm.size == 0:
        return
    with np.errstate(all="ignore"):
        spread = max(float(np.max(np.abs(prof.T(zm) - prof.Tbar))), float(np.max(np.abs(prof.pbar_of(zm) - prof.pbar))))
    scale = max(1.0, abs(prof.Tbar), abs(prof.pbar))
    if not spread <= CONSERVATION_FACTOR * tol * scale:
        raise ConvergenceError(
            f"{what}: T(z) and pbar(z) along the profile differ from Tbar, pbar by {spread:.3g} (allowed "
            f"{CONSERVATION_FACTOR * tol * scale:.1e}) although the quadrature's estimate is {prof.error_estimate:.3g}: "
            "the plateau panels are not resolved (a plateau next to a locking radius?); not resolvable at this "
            "n / n_gauss", {"error_estimate": prof.error_estimate, "conservation_error": spread, "tol": tol})


def profile(model: SlenderModel, pbar: float, Tbar: float, *, n: int = N_CHEB, n_gauss: int = N_GAUSS,
            near: float = 0.1, tol: float = 1e-10) -> Profile:
    r"""The periodic equilibrium profile with constants :math:`(\bar p, \bar T)` between its turning points.

    The turning points are consecutive roots of F with F > 0 (and D > 0) between them.  A turning
    point close to a critical point c of F (a uniform state of the same pressure; closer than
    ``near`` times the distance to the F maximum) is represented as a cluster with
    :math:`\epsilon = \bar T - T_u(c)`, so long threads and plateaus keep full accuracy in z.

    Raises
    ------
    NoSolutionError
        If no bounded profile exists for the pair (names the pair and what is missing).
    """
    pbar, Tbar = real_number("pbar", pbar), real_number("Tbar", Tbar)
    for nm, v in (("pbar", pbar), ("Tbar", Tbar)):
        if not math.isfinite(v):
            raise ValueError(f"{nm}={v!r} must be finite")
    kt = profile_table(model)
    par = model.par
    lo, hi = model.scan_range()
    # the critical points of F are the uniform states of pressure pbar: one per monotone branch of
    # P, the branches separated by the spinodal radii (exact roots, however close to a spinodal)
    from .coexistence import critical_point, pressure_root, spinodal_radii

    edges = [lo, hi]
    if model.alpha > critical_point(model).alpha_c:
        edges = [lo, *spinodal_radii(model), hi]
    P = model.kernels("uniform").P
    crit = []
    for x0, x1 in zip(edges[:-1], edges[1:]):
        d0, d1 = P(x0, par) - pbar, P(x1, par) - pbar
        if d0 * d1 < 0:
            crit.append(pressure_root(model, pbar, x0, x1))
    pts = [lo, *crit, hi]
    Fv = [Q._F(x, pbar, Tbar, kt, par) for x in pts]
    roots = []
    for i in range(len(pts) - 1):
        if Fv[i] * Fv[i + 1] < 0:
            roots.append(Q.root_F(pts[i], pts[i + 1], pbar, Tbar, kt, par))
    branches = []
    for r0, r1 in zip(roots[:-1], roots[1:]):
        mid = 0.5 * (r0 + r1)
        Fm = Q._F(mid, pbar, Tbar, kt, par)
        if Fm > 0 and 2 * mid - Fm > 0:
            branches.append((r0, r1))
    if not branches:
        raise NoSolutionError(
            f"(pbar={pbar!r}, Tbar={Tbar!r}) at alpha={model.alpha!r}: no bounded equilibrium profile "
            f"(roots of h'^2 found at {['%.6g' % r for r in roots]}; need two with h'^2 > 0 between)"
        )
    if len(branches) > 1:
        # several disjoint oscillations: take the one around the unstable uniform state of pbar
        branches.sort(key=lambda br: -(br[1] - br[0]))
    a, b = branches[0]
    hm = Q.root_F1(a + 1e-12 * (b - a), b - 1e-12 * (b - a), pbar, kt, par)

    def end(r, side):
        cs = [c for c in crit if (c < r if side < 0 else c > r)]
        if cs:
            c = max(cs) if side < 0 else min(cs)
            eps = -Q._F(c, pbar, Tbar, kt, par)
            if eps > 0 and abs(r - c) < near * abs(hm - c) and Q._F2(c, pbar, kt, par) > 0:
                return End("cluster", c, math.log(eps))
        return End("simple", r)

    for r in (a, b):
        model.check_radius(r, "turning point")
    data = build_branch(model, pbar, Tbar, end(a, -1), end(b, +1), n=n, n_gauss=n_gauss)
    prof = Profile(model=model, kind="periodic", data=data)
    prof._shift(data["z_lo"])
    _check_estimate(prof, tol, f"profile(pbar={pbar!r}, Tbar={Tbar!r}) at alpha={model.alpha!r}")
    return prof


def periodic_from_clusters(model: SlenderModel, pbar: float, Tbar: float, lo: End, hi: End, *, n: int = N_CHEB,
                           n_gauss: int = N_GAUSS) -> Profile:
    """Periodic profile from explicitly given ends (used by the selection solver, where the thread's
    log eps is known exactly rather than from the difference Tbar - T_u(c))."""
    data = build_branch(model, pbar, Tbar, lo, hi, n=n, n_gauss=n_gauss)
    prof = Profile(model=model, kind="periodic", data=data)
    prof._shift(data["z_lo"])
    return prof


__all__ = ["coexistence_profile", "bead", "profile", "build_branch", "End", "periodic_from_clusters", "AdmissibilityError"]
