r"""Singularity-adapted Chebyshev quadrature of slender equilibrium profiles (generic, compiled once).

The Beltrami first integral of the slender Lagrangian
:math:`\mathcal L = a(h)\sqrt{1+h'^2} + E(h) - \bar p h^2` (surface density
:math:`a(h)\sqrt{1+h'^2}`, elastic line energy :math:`E`) gives the slope as a function of the radius,

.. math:: h'^2 = f(h) = \frac{F\,(a + D)}{D^2}, \qquad F(h) = U(h) - \bar T - \bar p h^2,
          \qquad D = a - F = \frac{a}{\sqrt{1+h'^2}},

with the uniform line energy :math:`U(h) = a(h) + E(h)`; the paper's case is :math:`a = 2h`
(``nd_T``).  A profile is the quadrature :math:`z(h) = \int \mathrm dh/\sqrt f` between turning
points.  Panel kinds (the singular ends are removed analytically):

* 0: plain panel in h (F bounded away from 0);
* 1: simple root r (turning point): :math:`h = r + \sigma s^2`, :math:`F/(h-r) = \int_0^1 F'(r + t(h-r))dt`;
* 2: cluster at a critical point c of F (:math:`F'(c) = 0`, :math:`F(c) = -\epsilon \le 0`): with
  :math:`y = \sigma(h-c)\sqrt{M(h)}`, :math:`M = \int_0^1 (1-t)F''(c + t(h-c))dt` (Taylor remainder,
  no cancellation), :math:`F = y^2 - \epsilon` exactly and :math:`v = \log(y + \sqrt{y^2-\epsilon})`
  gives a smooth :math:`dz/dv`; :math:`\epsilon` is carried as :math:`\ell = \log\epsilon`;
* 3: double root in :math:`\xi = \log|h - c|` (COAS plateau);
* 4: plateau tail in :math:`x = |h - c|`.

Each panel holds Chebyshev series of h(t), dz/dt, z(t) and V(t) = int h^2 dz (volume / pi).

The material and the surface energy enter only through the kernel table ``kt`` (addresses of
generated kernels, layout :data:`LAYOUT`), checked by :meth:`capelastic.codegen.Layout.bind`
before anything here runs: this module is compiled once per installation, whatever the law.
"""

import math

import numba as nb
import numpy as np

from ..codegen.abi import call_scalar, call_vector
from ..codegen.contract import Layout

#: Kernels the quadrature calls, in kernel-table order (functions of h unless noted).
LAYOUT = Layout("the profile quadrature (capelastic.numerics.quadrature)", [
    ("U0", "scalar", 1, 1),   # U(h) = a(h) + E(h): uniform line energy (surface at h' = 0, elastic)
    ("U1", "scalar", 1, 1),   # dU/dh
    ("U2", "scalar", 1, 1),   # d2U/dh2
    ("U3", "scalar", 1, 1),   # d3U/dh3
    ("A", "scalar", 1, 1),    # a(h): surface density per unit length at h' = 0
    ("A1", "scalar", 1, 1),   # da/dh
    ("TP", "vector", 4, 2),   # (h, h', h'', pbar) -> (T of nd_T, pbar of nd_P) along a profile
])
K_U0, K_U1, K_U2, K_U3, K_A, K_A1, K_TP = range(7)

#: Panel kinds (see the module docstring).
PLAIN, SIMPLE, CLUSTER, PLATEAU, TAIL = range(5)
#: The record of a flat cluster extension beyond the last panel:
#: ext = [active, c, sig, ell, v_edge, z_edge, slope, Mc].
EXT_ACTIVE, EXT_C, EXT_SIG, EXT_ELL, EXT_V, EXT_Z, EXT_SLOPE, EXT_M = range(8)


@nb.njit(cache=True, inline="always")
def _k(kt, i, x, par):
    return call_scalar(kt[i], x, par.ctypes)


PANEL_W = 12  # columns of the panel parameter table


@nb.njit(cache=True)
def _F(x, pb, T, kt, par):
    return _k(kt, K_U0, x, par) - T - pb * x * x


@nb.njit(cache=True)
def _F1(x, pb, kt, par):
    return _k(kt, K_U1, x, par) - 2.0 * pb * x


@nb.njit(cache=True)
def _F2(x, pb, kt, par):
    return _k(kt, K_U2, x, par) - 2.0 * pb


@nb.njit(cache=True)
def _seg(c, x, pb, kt, par, qd, mode):
    # int_0^1 g(t) dt with g = (1-t) F2(c + t x) (mode 0), (1-t) t F3(c + t x) (mode 1) or
    # F1(c + t x) (mode 2) (Fk the k-th derivative of F), by Gauss-Legendre rules mapped towards an
    # end that lies near a singularity of the elastic energy (qd[1], qd[2]: h = 0, locking radii),
    # where a plain rule would converge slowly (thin threads, Gent threads close to locking).
    if x == 0.0:
        if mode == 0:
            return 0.5 * _F2(c, pb, kt, par)
        if mode == 1:
            return _k(kt, K_U3, c, par) / 6.0
        return _F1(c, pb, kt, par)
    ax = abs(x)
    # distances (in units of t) of the singular radii from the ends t = 0 (h = c) and t = 1 (h = c + x)
    if x > 0.0:
        d0 = (c - qd[1]) / ax
        d1 = (qd[2] - (c + x)) / ax
    else:
        d0 = (qd[2] - c) / ax
        d1 = ((c + x) - qd[1]) / ax
    # Each half of [0, 1] is mapped by t = d (exp(s log(1 + 1/(2d))) - 1) (d: distance of the
    # singularity from that end), which moves the near-singularity to s = -inf: Gauss-Legendre in s
    # then converges geometrically for any d, and the rule depends smoothly on x (no switching, so
    # the profile's series stay smooth to rounding).
    if not (math.isfinite(d0) and math.isfinite(d1)):
        # one singular side at most (laws without locking): a single rule on [0, 1] mapped towards
        # that side; the choice is fixed per model, so smooth in x
        toward0 = math.isfinite(d0)
        return _mapped_rule(c, x, pb, kt, par, qd, mode, d0 if toward0 else d1, 1.0, toward0)
    return (_mapped_rule(c, x, pb, kt, par, qd, mode, d0, 0.5, True)
            + _mapped_rule(c, x, pb, kt, par, qd, mode, d1, 0.5, False))


@nb.njit(cache=True)
def _mapped_rule(c, x, pb, kt, par, qd, mode, d, span, toward0):
    # Gauss-Legendre on the piece of [0, 1] of length `span` next to t = 0 (toward0) or t = 1,
    # mapped by u = d (exp(s log(1 + span/d)) - 1) towards that end (d: distance of the singularity
    # from it, in units of t; d = inf gives the plain rule).
    K = int(qd[0])
    lam = math.log1p(span / d) if math.isfinite(d) else 0.0
    tot = 0.0
    for i in range(K):
        sn = 0.5 * (qd[3 + i] + 1.0)
        if lam > 1e-12:
            u = d * math.expm1(sn * lam)
            du = lam * (u + d)
        else:
            u = span * sn
            du = span
        t = u if toward0 else 1.0 - u
        wt = 0.5 * qd[3 + K + i] * du
        hh = c + t * x
        if mode == 0:
            tot += wt * (1.0 - t) * _F2(hh, pb, kt, par)
        elif mode == 1:
            tot += wt * (1.0 - t) * t * _k(kt, K_U3, hh, par)
        else:
            tot += wt * _F1(hh, pb, kt, par)
    return tot


@nb.njit(cache=True)
def _M(c, x, pb, kt, par, qd):
    # M(h) = int_0^1 (1 - t) F2(c + t x) dt and dM/dh = int_0^1 (1 - t) t F3(c + t x) dt, x = h - c
    return _seg(c, x, pb, kt, par, qd, 0), _seg(c, x, pb, kt, par, qd, 1)


@nb.njit(cache=True)
def _Monly(c, x, pb, kt, par, qd):
    return _seg(c, x, pb, kt, par, qd, 0)


@nb.njit(cache=True)
def _Fr(r, x, pb, kt, par, qd):
    # F(h) / (h - r) = int_0^1 F1(r + t x) dt for a root r of F, x = h - r
    return _seg(r, x, pb, kt, par, qd, 2)


@nb.njit(cache=True)
def root_F(a, b, pb, T, kt, par):
    # Bracketed root of F on [a, b] (Illinois regula falsi, then bisection safeguard).
    fa = _F(a, pb, T, kt, par)
    fb = _F(b, pb, T, kt, par)
    if fa == 0.0:
        return a
    if fb == 0.0:
        return b
    if fa * fb > 0.0:
        return math.nan
    side = 0
    for it in range(300):
        c = (a * fb - b * fa) / (fb - fa)
        if not (min(a, b) < c < max(a, b)):
            c = 0.5 * (a + b)
        fc = _F(c, pb, T, kt, par)
        if fc == 0.0 or abs(b - a) <= 4e-16 * abs(c):
            return c
        if fc * fb < 0.0:
            a = b
            fa = fb
            b = c
            fb = fc
            side = 0
        else:
            b = c
            fb = fc
            if side == 1:
                fa *= 0.5
            side = 1
    return 0.5 * (a + b)


@nb.njit(cache=True)
def root_F1(a, b, pb, kt, par):
    # Bracketed root of F' = 2h (P(h) - pbar) on [a, b]: a critical point of F (a uniform state).
    fa = _F1(a, pb, kt, par)
    fb = _F1(b, pb, kt, par)
    if fa * fb > 0.0:
        return math.nan
    for it in range(200):
        c = 0.5 * (a + b)
        fc = _F1(c, pb, kt, par)
        if fc == 0.0 or abs(b - a) <= 4e-16 * abs(c):
            return c
        if fc * fa < 0.0:
            b = c
            fb = fc
        else:
            a = c
            fa = fc
    return 0.5 * (a + b)


@nb.njit(cache=True)
def _cheb_table(n):
    # cos(pi k (j + 1/2) / n): the transform from values at first-kind points to coefficients
    tab = np.empty((n, n))
    for k in range(n):
        for j in range(n):
            tab[k, j] = math.cos(math.pi * k * (j + 0.5) / n)
    return tab


@nb.njit(cache=True)
def _cheb_coeffs(f, out, tab):
    n = f.shape[0]
    for k in range(n):
        s = 0.0
        for j in range(n):
            s += f[j] * tab[k, j]
        out[k] = s * (2.0 / n) if k > 0 else s / n


@nb.njit(cache=True)
def _cheb_integrate(a, out, scale):
    # out (len n+1): coefficients of int_{-1}^{x} sum a_k T_k, times scale (= dt/dx)
    n = a.shape[0]
    for k in range(n + 1):
        out[k] = 0.0
    for k in range(1, n + 1):
        am = a[k - 1] * (2.0 if k - 1 == 0 else 1.0)
        ap = a[k + 1] if k + 1 < n else 0.0
        out[k] = (am - ap) / (2.0 * k) * scale
    s = 0.0
    for k in range(1, n + 1):
        s += out[k] * (1.0 if k % 2 == 0 else -1.0)
    out[0] = -s


@nb.njit(cache=True)
def _clenshaw(c, n, x):
    b1 = 0.0
    b2 = 0.0
    for k in range(n - 1, 0, -1):
        b0 = 2.0 * x * b1 - b2 + c[k]
        b2 = b1
        b1 = b0
    return x * b1 - b2 + c[0]


@nb.njit(cache=True)
def _clenshaw_d(c, n, x):
    # value, first and second derivative (w.r.t. x) of a Chebyshev series (recurrences for T_k'', T_k')
    t0 = 1.0
    t1 = x
    d0 = 0.0
    d1 = 1.0
    s0 = 0.0
    s1 = 0.0
    val = c[0] + (c[1] * x if n > 1 else 0.0)
    der = c[1] if n > 1 else 0.0
    sec = 0.0
    for k in range(2, n):
        t2 = 2.0 * x * t1 - t0
        d2 = 2.0 * t1 + 2.0 * x * d1 - d0
        s2 = 4.0 * d1 + 2.0 * x * s1 - s0
        val += c[k] * t2
        der += c[k] * d2
        sec += c[k] * s2
        t0, t1 = t1, t2
        d0, d1 = d1, d2
        s0, s1 = s1, s2
    return val, der, sec


@nb.njit(cache=True)
def _v_to_y(v, ell):
    # y = (e^v + eps e^-v) / 2 with eps = e^ell (ell = -inf for a double root)
    if ell == -math.inf:
        return 0.5 * math.exp(v)
    return 0.5 * (math.exp(v) + math.exp(ell - v))


@nb.njit(cache=True)
def _cluster_h(c, sig, y, xg, pb, kt, par, qd):
    # Solve y = x sqrt(M(c + sig x)) for x >= 0 by Newton (x from the initial guess xg).
    x = xg
    for it in range(60):
        m, dm = _M(c, sig * x, pb, kt, par, qd)
        sm = math.sqrt(m)
        r = x * sm - y
        d = sm + x * sig * dm / (2.0 * sm)
        dx = r / d
        x -= dx
        if x < 0.0:
            x = 0.5 * (x + dx)
        if abs(dx) <= 2e-16 * (abs(x) + 1e-300):
            break
    return c + sig * x, x


@nb.njit(cache=True)
def _node_values(kind, prm, t, pb, T, kt, par, qd, xg):
    # h, dh/dt, dz/dt at variable value t for a panel of the given kind and parameters.
    if kind == 0:
        h = t
        F = _F(h, pb, T, kt, par)
        a = _k(kt, K_A, h, par)
        D = a - F
        return h, 1.0, D / math.sqrt(F * (a + D)), 0.0
    if kind == 1:
        r = prm[0]
        sig = prm[1]
        h = r + sig * t * t
        fr = sig * _Fr(r, h - r, pb, kt, par, qd)
        F = t * t * fr
        a = _k(kt, K_A, h, par)
        D = a - F
        return h, 2.0 * sig * t, 2.0 * sig * D / math.sqrt(fr * (a + D)), 0.0
    if kind == 3:
        # double root at c, variable xi = log|h - c|: h = c + sig e^xi, F = x^2 M(x) exactly
        c = prm[0]
        sig = prm[1]
        x = math.exp(t)
        h = c + sig * x
        m = _Monly(c, sig * x, pb, kt, par, qd)
        a = _k(kt, K_A, h, par)
        D = a - x * x * m
        return h, sig * x, sig * D / math.sqrt(m * (a + D)), x
    # kind 2
    c = prm[0]
    sig = prm[1]
    ell = prm[2]
    y = _v_to_y(t, ell)
    h, x = _cluster_h(c, sig, y, xg, pb, kt, par, qd)
    m, dm = _M(c, sig * x, pb, kt, par, qd)
    sm = math.sqrt(m)
    yh = sig * sm + x * dm / (2.0 * sm)  # dy/dh
    F = y * y - (0.0 if ell == -math.inf else math.exp(ell))
    a = _k(kt, K_A, h, par)
    D = a - F
    dzdv = D / (yh * math.sqrt(a + D))
    sF = math.sqrt(max(F, 0.0))
    return h, sF / yh, dzdv, x


@nb.njit(cache=True)
def build_panel(kind, prm, t0, t1, n, pb, T, kt, par, qd, tab):
    # Fill one panel row: [kind, prm0..2, t0, t1, z0(0), V0(0), ...] and its series.
    hv = np.empty(n)
    zt = np.empty(n)
    vt = np.empty(n)
    xg = prm[3]
    yg = _v_to_y(t1, prm[2]) if kind == 2 else 1.0
    for j in range(n):
        xj = tab[1, j]  # cos(pi (j + 1/2) / n), the j-th first-kind point
        tj = 0.5 * (t0 + t1) + 0.5 * (t1 - t0) * xj
        # nodes run from t1 down to t0: x scales like y, so the previous ratio x/y is a good guess
        if kind == 2:
            yj = _v_to_y(tj, prm[2])
            xg = xg * (yj / yg)
            yg = yj
        if kind == 4:
            # plateau tail in x = |h - c|: store Q = (dz/dxi - G_c) / x, smooth in x (G_c = prm[2])
            h, dh, dz, x = _node_values(3, prm, math.log(tj), pb, T, kt, par, qd, xg)
            hv[j] = h
            zt[j] = (dz - prm[2]) / tj
            vt[j] = 0.0
            continue
        h, dh, dz, x = _node_values(kind, prm, tj, pb, T, kt, par, qd, xg)
        if kind == 2:
            xg = x
            hv[j] = x / yg  # q = x / y = 1/sqrt(M): smooth and slowly varying, unlike h(v) ~ e^v
        else:
            hv[j] = h
        zt[j] = dz
        vt[j] = h * h * dz
    ch = np.empty(n)
    cz = np.empty(n)
    cv = np.empty(n)
    _cheb_coeffs(hv, ch, tab)
    _cheb_coeffs(zt, cz, tab)
    _cheb_coeffs(vt, cv, tab)
    cZ = np.empty(n + 1)
    cV = np.empty(n + 1)
    _cheb_integrate(cz, cZ, 0.5 * (t1 - t0))
    _cheb_integrate(cv, cV, 0.5 * (t1 - t0))
    ok = True
    for j in range(n):
        if not (math.isfinite(hv[j]) and math.isfinite(zt[j])):
            ok = False
    # a posteriori error estimate: size of the last two coefficients of dz/dt times the panel length
    err = (abs(cz[n - 1]) + abs(cz[n - 2])) * abs(t1 - t0)
    return ch, cz, cZ, cV, ok, err


@nb.njit(cache=True)
def panel_edges_cluster(v0, va, vspan, first, growth):
    # Graded panel edges in v from va down to max(v0, va - vspan): lengths first, first, first*growth,
    # ... (short near the top, where y = O(1) and the map h(v) bends; long in the exponential tail)
    edges = np.empty(64)
    edges[0] = va
    k = 1
    L = first
    lo = max(v0, va - vspan)
    while edges[k - 1] > lo and k < 63:
        e = edges[k - 1] - L
        if k >= 2:
            L *= growth
        if e < lo + 1e-3:
            e = lo
        edges[k] = e
        k += 1
    return edges[:k][::-1].copy()


@nb.njit(cache=True)
def cluster_v(c, sig, ell, h, pb, kt, par, qd):
    # v(h) for a cluster end (inverse of the panel map)
    x = sig * (h - c)
    m, dm = _M(c, sig * x, pb, kt, par, qd)
    y = x * math.sqrt(m)
    eps = 0.0 if ell == -math.inf else math.exp(ell)
    F = max(y * y - eps, 0.0)
    return math.log(y + math.sqrt(F))


@nb.njit(cache=True)
def cluster_slope(c, sig, pb, kt, par):
    # dz/dv in the limit y -> 0: sig sqrt(2c / F''(c)) (inverse exponential rate of approach)
    return sig * math.sqrt(_k(kt, K_A, c, par) / _F2(c, pb, kt, par))


@nb.njit(cache=True)
def eval_series(row_c, n, t0, t1, t):
    x = (2.0 * t - t0 - t1) / (t1 - t0)
    return _clenshaw(row_c, n, x)


@nb.njit(cache=True)
def eval_series_d(row_c, n, t0, t1, t):
    x = (2.0 * t - t0 - t1) / (t1 - t0)
    s = 2.0 / (t1 - t0)
    v, d, dd = _clenshaw_d(row_c, n, x)
    return v, d * s, dd * s * s


@nb.njit(cache=True)
def solve_t(cZ, n, t0, t1, z0, z, cz):
    # t on [t0, t1] with z0 + Z(t) = z: safeguarded Newton on the integrated series.
    lo = t0
    hi = t1
    zlo = z0 + eval_series(cZ, n + 1, t0, t1, t0)
    zhi = z0 + eval_series(cZ, n + 1, t0, t1, t1)
    inc = zhi > zlo
    t = t0 + (t1 - t0) * (z - zlo) / (zhi - zlo) if zhi != zlo else 0.5 * (t0 + t1)
    t = min(max(t, t0), t1)
    for it in range(100):
        f = z0 + eval_series(cZ, n + 1, t0, t1, t) - z
        if (f < 0.0) == inc:
            lo = t
        else:
            hi = t
        d = eval_series(cz, n, t0, t1, t)
        tn = t - f / d if d != 0.0 else 0.5 * (lo + hi)
        if not (min(lo, hi) <= tn <= max(lo, hi)):
            tn = 0.5 * (lo + hi)
        if abs(tn - t) <= 1e-15 * (abs(t) + abs(t1 - t0)):
            return tn
        t = tn
    return t


@nb.njit(cache=True)
def _eval_tail(pr, xt, zt, cS, cQ, n, z):
    # Plateau tail: z - zt = G_c log(x/xt) + S(x) - S(xt), S' = Q; Newton in u = log(x/xt) <= 0.
    c = pr[0]
    sig = pr[1]
    Gc = pr[2]
    St = eval_series(cS, n + 1, 0.0, xt, xt)
    u = min((z - zt) / Gc, 0.0)
    for it in range(60):
        if u < -700.0:
            break
        x = xt * math.exp(u)
        f = Gc * u + eval_series(cS, n + 1, 0.0, xt, x) - St - (z - zt)
        G = Gc + x * eval_series(cQ, n, 0.0, xt, x)
        du = f / G
        un = min(u - du, 0.0)
        if abs(un - u) <= 1e-15 * max(1.0, abs(u)):
            u = un
            break
        u = un
    if u < -700.0:
        return c, 0.0, 0.0, -1
    x = xt * math.exp(u)
    Q, dQ, _ = eval_series_d(cQ, n, 0.0, xt, x)
    G = Gc + x * Q
    dG = Q + x * dQ
    return c + sig * x, sig * x / G, sig * x * (G - x * dG) / (G * G * G), -1


@nb.njit(cache=True)
def eval_h(kinds, prm, tt, z0, zlo, ch, cZ, cz, n, z, pb, kt, par, qd):
    # h(z) on the panels (z inside the covered range), with h', h'' from the series.  The panels
    # tile the branch in increasing z: zlo[p] is the lower z of panel p (binary search).
    npan = kinds.shape[0]
    p0 = min(max(np.searchsorted(zlo, z, side="right") - 1, 0), npan - 1)
    p = p0
    if kinds[p] == 4:
        return _eval_tail(prm[p], tt[p, 1], z0[p], cZ[p], cz[p], n, z)
    t = solve_t(cZ[p], n, tt[p, 0], tt[p, 1], z0[p], z, cz[p])
    h, ht, htt = eval_series_d(ch[p], n, tt[p, 0], tt[p, 1], t)
    zt, ztt, _ = eval_series_d(cz[p], n, tt[p, 0], tt[p, 1], t)
    if kinds[p] == 0:
        h = t
        ht = 1.0
        htt = 0.0
    elif kinds[p] == 1:
        h = prm[p, 0] + prm[p, 1] * t * t
        ht = 2.0 * prm[p, 1] * t
        htt = 2.0 * prm[p, 1]
    elif kinds[p] == 3:
        x = math.exp(t)
        h = prm[p, 0] + prm[p, 1] * x
        ht = prm[p, 1] * x
        htt = ht
    else:
        # cluster panel: the series q(v) = x/y only seeds Newton; h(v) is then exact, and
        # h', h'' follow from the exact map (F = Y^2, Y = (e^v - eps e^-v)/2), because the
        # second derivative of an interpolant would amplify rounding by O(n^4) at panel ends
        c = prm[p, 0]
        sig = prm[p, 1]
        ell = prm[p, 2]
        y = _v_to_y(t, ell)
        Y = y - (0.0 if ell == -math.inf else math.exp(ell - t))
        hh, x = _cluster_h(c, sig, y, y * h, pb, kt, par, qd)
        m, dm = _M(c, sig * x, pb, kt, par, qd)
        sm = math.sqrt(m)
        yh = sig * sm + x * dm / (2.0 * sm)
        hv = Y / yh
        a = _k(kt, K_A, hh, par)
        a1 = _k(kt, K_A1, hh, par)
        D = a - Y * Y
        S = a + D
        zv = D / (yh * math.sqrt(S))
        hz = Y * math.sqrt(S) / D
        dhz = (y * math.sqrt(S) + Y * (2.0 * a1 * hv - 2.0 * Y * y) / (2.0 * math.sqrt(S))) / D \
            - Y * math.sqrt(S) * (a1 * hv - 2.0 * Y * y) / (D * D)
        return hh, hz, dhz / zv, p
    hz = ht / zt
    hzz = (htt - hz * ztt) / (zt * zt)
    return h, hz, hzz, p


@nb.njit(cache=True)
def eval_profile(zq, kinds, prm, tt, z0, zlo, ch, cZ, cz, n, ext_lo, ext_hi, pb, kt, par, qd):
    # h, h', h'' at the points zq of the rising branch: panels, plus the flat cluster extensions
    # (z below ext_lo[5] or above ext_hi[5]) where dz/dv is constant to rounding.
    # ext = [active, c, sig, ell, v_edge, z_edge, slope, Mc]
    m = zq.shape[0]
    H = np.empty(m)
    HZ = np.empty(m)
    HZZ = np.empty(m)
    for i in range(m):
        z = zq[i]
        ext = ext_lo
        use = ext_lo[0] > 0.5 and z < ext_lo[5]
        if not use and ext_hi[0] > 0.5 and z > ext_hi[5]:
            ext = ext_hi
            use = True
        if use:
            c = ext[1]
            sig = ext[2]
            ell = ext[3]
            v = ext[4] + (z - ext[5]) / ext[6]
            if ext[0] > 1.5:
                # double root in xi = log|h - c|: h = c + sig e^xi exactly
                x = math.exp(v)
                H[i] = c + sig * x
                HZ[i] = sig * x / ext[6]
                HZZ[i] = sig * x / (ext[6] * ext[6])
                continue
            if ell != -math.inf and v < 0.5 * ell:
                v = 0.5 * ell  # at the turning point (callers reflect periodic orbits before)
            y = _v_to_y(v, ell)
            sM = math.sqrt(ext[7])
            eps = 0.0 if ell == -math.inf else math.exp(ell)
            sF = math.sqrt(max(y * y - eps, 0.0))
            H[i] = c + sig * y / sM
            HZ[i] = sig * sF / sM / ext[6]
            HZZ[i] = sig * y / sM / (ext[6] * ext[6])
        else:
            h, hz, hzz, p = eval_h(kinds, prm, tt, z0, zlo, ch, cZ, cz, n, z, pb, kt, par, qd)
            H[i] = h
            HZ[i] = hz
            HZZ[i] = hzz
    return H, HZ, HZZ


@nb.njit(cache=True)
def z_of_h(hq, kinds, prm, tt, hend, z0, cZ, n, ext_lo, ext_hi, pb, kt, par, qd):
    # z(h) on the rising branch; hend[p] = (h at t0, h at t1).  nan outside the branch.
    m = hq.shape[0]
    out = np.empty(m)
    npan = kinds.shape[0]
    for i in range(m):
        h = hq[i]
        out[i] = math.nan
        found = False
        for p in range(npan):
            a = min(hend[p, 0], hend[p, 1])
            b = max(hend[p, 0], hend[p, 1])
            if a <= h <= b:
                k = kinds[p]
                if k == 0:
                    t = h
                elif k == 1:
                    t = math.sqrt(max(prm[p, 1] * (h - prm[p, 0]), 0.0))
                elif k == 4:
                    x = prm[p, 1] * (h - prm[p, 0])
                    xt = tt[p, 1]
                    if x <= 0.0:
                        out[i] = -math.inf * prm[p, 1]
                    else:
                        St = eval_series(cZ[p], n + 1, 0.0, xt, xt)
                        out[i] = z0[p] + prm[p, 2] * math.log(x / xt) + eval_series(cZ[p], n + 1, 0.0, xt, x) - St
                    found = True
                    break
                elif k == 3:
                    t = math.log(max(prm[p, 1] * (h - prm[p, 0]), 1e-300))
                else:
                    t = cluster_v(prm[p, 0], prm[p, 1], prm[p, 2], h, pb, kt, par, qd)
                t = min(max(t, tt[p, 0]), tt[p, 1])
                out[i] = z0[p] + eval_series(cZ[p], n + 1, tt[p, 0], tt[p, 1], t)
                found = True
                break
        if found:
            continue
        for e in range(2):
            ext = ext_lo if e == 0 else ext_hi
            if ext[0] < 0.5:
                continue
            c = ext[1]
            sig = ext[2]
            x = sig * (h - c)
            if x < 0.0:
                continue
            if ext[0] > 1.5:
                if 0.0 < x <= math.exp(ext[4]) * (1.0 + 1e-12):
                    out[i] = ext[5] + ext[6] * (math.log(x) - ext[4])
                    break
                continue
            # only the part of the branch between the cluster and the panel edge
            yedge = _v_to_y(ext[4], ext[3])
            y = x * math.sqrt(ext[7])
            if y <= yedge * (1.0 + 1e-12):
                eps = 0.0 if ext[3] == -math.inf else math.exp(ext[3])
                if y * y >= eps:
                    v = math.log(y + math.sqrt(y * y - eps))
                    out[i] = ext[5] + ext[6] * (v - ext[4])
                break
    return out


@nb.njit(cache=True)
def tension_pressure(H, HZ, HZZ, pb, kt, par):
    # T(z) (Beltrami integral, nd_T) and pbar(z) (Euler-Lagrange, nd_P) evaluated on the profile's
    # own h, h', h'' through the model's kernel TP(h, h', h'', pbar) -> (T, pbar).
    m = H.shape[0]
    T = np.empty(m)
    Pz = np.empty(m)
    xin = np.empty(4)
    out = np.empty(2)
    addr = kt[K_TP]
    for i in range(m):
        xin[0] = H[i]
        xin[1] = HZ[i]
        xin[2] = HZZ[i]
        xin[3] = pb
        call_vector(addr, xin.ctypes, par.ctypes, out.ctypes)
        T[i] = out[0]
        Pz[i] = out[1]
    return T, Pz


@nb.njit(cache=True)
def assemble(kinds, prm, tt, dirs, n, pb, T, kt, par, qd):
    # Build every panel of a branch and chain z and V along it (z increasing with h); one compiled
    # call instead of a Python loop over panels.
    npan = kinds.shape[0]
    z0 = np.empty(npan)
    V0 = np.empty(npan)
    zlo = np.empty(npan)
    hend = np.empty((npan, 2))
    ch = np.empty((npan, n))
    cz = np.empty((npan, n))
    cZ = np.empty((npan, n + 1))
    cV = np.empty((npan, n + 1))
    err = 0.0
    zrun = 0.0
    Vrun = 0.0
    bad = -1
    tab = _cheb_table(n)
    for p in range(npan):
        t0 = tt[p, 0]
        t1 = tt[p, 1]
        c_h, c_z, c_Z, c_V, ok, e = build_panel(kinds[p], prm[p], t0, t1, n, pb, T, kt, par, qd, tab)
        if not ok and bad < 0:
            bad = p
        ch[p] = c_h
        cz[p] = c_z
        cZ[p] = c_Z
        cV[p] = c_V
        Zt1 = eval_series(c_Z, n + 1, t0, t1, t1)
        Vt1 = eval_series(c_V, n + 1, t0, t1, t1)
        if kinds[p] == 4:
            # the tail runs from the panel edge x_t (z0 = z there) to the plateau at z = -+inf
            z0[p] = zrun
            V0[p] = Vrun
            zlo[p] = -math.inf if prm[p, 1] > 0 else zrun
        elif dirs[p] > 0:
            z0[p] = zrun
            V0[p] = Vrun
            zrun += Zt1
            Vrun += Vt1
        else:
            z0[p] = zrun - Zt1
            V0[p] = Vrun - Vt1
            zrun = z0[p]
            Vrun = V0[p]
        if kinds[p] != 4:
            zlo[p] = min(z0[p], z0[p] + Zt1)
        k = kinds[p]
        for j in range(2):
            t = t0 if j == 0 else t1
            if k == 3:
                hend[p, j] = prm[p, 0] + prm[p, 1] * math.exp(t)
            elif k == 2:
                hend[p, j] = prm[p, 0] + prm[p, 1] * _v_to_y(t, prm[p, 2]) * eval_series(c_h, n, t0, t1, t)
            elif k == 0:
                hend[p, j] = t
            elif k == 4:
                hend[p, j] = prm[p, 0] + prm[p, 1] * t
            else:
                hend[p, j] = prm[p, 0] + prm[p, 1] * t * t
        err = max(err, e)
    return z0, V0, zlo, hend, ch, cz, cZ, cV, err, zrun, Vrun, bad
