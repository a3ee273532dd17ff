r"""Generalised eigenproblems :math:`A x = \omega B x` and the axisymmetric dispersion relation.

Generic utilities (any pencil, reused by later issues):

* :func:`balance` -- row/column equilibration (QZ's backward error is normwise; the collocation
  rows differ by many orders of magnitude);
* :func:`finite_eigenpairs` -- dense QZ (``scipy.linalg.eig``), infinite eigenvalues (zero rows
  of ``B``: constraints and boundary conditions) filtered from the homogeneous pairs;
* :func:`refine` -- Newton on the bordered system :math:`(A - \omega B)x = 0`, :math:`c^H x = 1`
  (quadratic convergence; one LU of size N+1 per step);
* :func:`track` -- follow one eigenvalue along a parameter (predictor + :func:`refine`, with a full
  QZ fallback);
* :class:`QuadraticInQ` -- a pencil polynomial in a parameter, :math:`A(q) = A_0 + qA_1 + q^2A_2`,
  assembled once from three evaluations.

The axisymmetric drivers (:func:`growth_rate`, :func:`spectrum`, :func:`eigenmode`,
:func:`fastest_mode`, :func:`marginal_alpha`, :func:`cutoff`) solve the collocation pencil of
:class:`capelastic.models.AxisymmetricModel`.  *Capillary branch*: the mode that, as
:math:`q \to 0`, tends to the slender law ``eq:dispersion`` (its larger root); it is continued in
q from ``q_start`` and is, for :math:`0 < q < q_m`, the only growing mode.  Where it is complex its
imaginary part is taken :math:`\ge 0`.
"""

from __future__ import annotations

import contextlib
import functools
import math

import attrs
import numpy as np
import scipy.linalg as sl

from ..errors import ConvergenceError, NoSolutionError

__all__ = [
    "balance", "finite_eigenpairs", "refine", "track", "continuation_path", "QuadraticInQ",
    "growth_rate", "spectrum", "eigenmode", "fastest_mode", "marginal_alpha", "cutoff", "default_n",
    "AxisymmetricMode", "AxisymmetricFastestMode", "N_MIN",
]

#: Fewest collocation points accepted (the parity grid needs a few interior points).
N_MIN = 4
#: Bound on physical capillary growth rates used to discard spurious, unresolved eigenvalues.
PHYSICAL_RATE_MAX = 10.0


# ============================================================================ generic
def single_threaded_blas():
    """Context limiting BLAS/LAPACK to one thread (threadpoolctl, if installed).

    The pencils are small (a few hundred rows): OpenBLAS threading costs more than it gains, and
    on a loaded 2-core machine it was measured 30x slower.
    """
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:  # pragma: no cover - optional dependency
        return contextlib.nullcontext()
    return threadpool_limits(1, user_api="blas")


def _blas1(fn):
    @functools.wraps(fn)
    def wrapper(*a, **k):
        with single_threaded_blas():
            return fn(*a, **k)

    return wrapper


def balance(A, B, iters: int = 4):
    """Equilibrate rows and columns of the pencil: returns ``(A', B', dc)`` with
    ``A' = Dr A Dc``, ``B' = Dr B Dc``; eigenvalues unchanged, eigenvectors ``x = dc * y``."""
    A = np.array(A, dtype=float, copy=True)
    B = np.array(B, dtype=float, copy=True)
    dc = np.ones(A.shape[1])
    for _ in range(iters):
        r = np.maximum(np.abs(A).max(axis=1), np.abs(B).max(axis=1))
        r[r == 0] = 1.0
        A /= r[:, None]
        B /= r[:, None]
        c = np.maximum(np.abs(A).max(axis=0), np.abs(B).max(axis=0))
        c[c == 0] = 1.0
        A /= c[None, :]
        B /= c[None, :]
        dc /= c
    return A, B, dc


def finite_eigenpairs(A, B, *, vectors: bool = False, omega_max: float = 1e8, balanced: bool = True):
    r"""Finite eigenvalues (and right eigenvectors) of :math:`A x = \omega B x` by QZ.

    Infinite eigenvalues (:math:`\beta = 0` in the homogeneous pair :math:`(\alpha, \beta)`) and
    spurious ones beyond ``omega_max`` are dropped.  Sorted by decreasing real part.
    """
    if balanced:
        Ab, Bb, dc = balance(A, B)
    else:
        Ab, Bb, dc = np.asarray(A), np.asarray(B), np.ones(np.shape(A)[1])
    if vectors:
        ab, V = sl.eig(Ab, Bb, right=True, homogeneous_eigvals=True, check_finite=False)
    else:
        ab = sl.eig(Ab, Bb, right=False, homogeneous_eigvals=True, check_finite=False)
    a, b = ab
    keep = np.abs(b) * omega_max > np.abs(a)
    w = a[keep] / b[keep]
    order = np.argsort(-w.real, kind="stable")
    w = w[order]
    if not vectors:
        return w
    V = (dc[:, None] * V)[:, keep][:, order]
    return w, V


def refine(A, B, omega, x=None, *, tol: float = 1e-14, maxit: int = 12, raise_on_fail: bool = True):
    r"""Newton on the bordered system for one eigenpair of :math:`A x = \omega B x`.

    .. math:: \begin{pmatrix} A - \omega B & -Bx \\ c^H & 0\end{pmatrix}
              \begin{pmatrix}\delta x\\ \delta\omega\end{pmatrix}
              = -\begin{pmatrix}(A-\omega B)x \\ c^H x - 1\end{pmatrix},

    ``c`` fixed from the initial vector.  If ``x`` is None it is taken from one inverse-iteration
    step at ``omega``.  Returns ``(omega, x, iterations)``.
    """
    A = np.asarray(A)
    B = np.asarray(B)
    N = A.shape[0]
    omega = complex(omega)
    if x is None:
        # one inverse-iteration step from a fixed pseudo-random vector (omega must not be an
        # eigenvalue to rounding: shift it off by a relative 1e-10)
        rng = np.random.default_rng(12345)
        M = A - omega * (1 + 1e-10) * B
        x = np.linalg.solve(M, B @ (rng.standard_normal(N) + 0j))
    x = np.asarray(x, dtype=complex)
    c = np.conj(x) / np.vdot(x, x)
    J = np.zeros((N + 1, N + 1), dtype=complex)
    J[N, :N] = c
    hist = []
    scale = max(abs(omega), 1e-6)
    for it in range(maxit):
        J[:N, :N] = A - omega * B
        J[:N, N] = -(B @ x)
        rhs = -np.concatenate([J[:N, :N] @ x, [c @ x - 1.0]])
        try:
            d = np.linalg.solve(J, rhs)
        except np.linalg.LinAlgError:
            break
        x = x + d[:N]
        omega = omega + d[N]
        step = abs(d[N])
        hist.append(step)
        if not np.isfinite(omega):
            break
        scale = max(abs(omega), 1e-6)
        if step <= tol * scale:
            return omega, x, it + 1
        # rounding floor of the discrete problem: steps stop shrinking at ~ eps * condition
        if it >= 1 and step > 0.1 * hist[-2] and step < 1e-10 * scale:
            return omega, x, it + 1
    if hist and hist[-1] < 1e-10 * scale and np.isfinite(omega):
        return omega, x, maxit
    if raise_on_fail:
        raise ConvergenceError(f"eigenpair refinement did not converge (omega={omega})",
                               {"history": hist, "omega": omega})
    return None, None, maxit


def continuation_path(qs, q_start: float, dq_max: float):
    """Sorted parameters from ``min(q_start, qs[0])`` through every ``qs`` with steps <= dq_max."""
    path = []
    last = min(q_start, qs[0])
    path.append(last)
    for x in qs:
        if x <= last:
            if x != last:
                path.append(x)
            continue
        k = int(math.ceil((x - last) / dq_max))
        for j in range(1, k):
            path.append(last + (x - last) * j / k)
        path.append(x)
        last = x
    return path


def _overlap(x, y) -> float:
    return abs(np.vdot(x, y)) / (np.linalg.norm(x) * np.linalg.norm(y))


def track(pencil, path, omega0, *, exclude=None, square: bool = False, tol: float = 1e-14,
          nudge: float = 1e-7, min_overlap: float = 0.9):
    r"""Follow one eigenvalue of ``pencil(p) -> (A, B)`` along the parameters ``path``.

    The first point is solved by QZ and the eigenvalue nearest ``omega0`` taken; later points start
    from a predictor (linear extrapolation of :math:`\omega`, or of :math:`\omega^2` when
    ``square`` -- smooth through the double root :math:`\omega = 0` of a conservative problem) and
    are refined by Newton.  A Newton result is accepted only if its eigenvector overlaps the
    previous one (``>= min_overlap``) and it is not the degenerate eigenvalue ``exclude``;
    otherwise a full QZ picks the eigenvector of largest overlap.  A small positive imaginary
    ``nudge`` lets a real start leave the real axis where a real pair turns complex; the member with
    Im >= 0 is kept.  Returns lists (omega, x).
    """
    def excluded(w):
        if exclude is None:
            return np.zeros(np.shape(w), dtype=bool)
        return np.abs(np.asarray(w) - exclude) <= 1e-8 * max(1.0, abs(exclude))

    out_w, out_x = [], []
    for i, p in enumerate(path):
        A, B = pencil(p)
        if i == 0:
            w, V = finite_eigenpairs(A, B, vectors=True)
            d = np.where(excluded(w), np.inf, np.abs(w - omega0))
            j = int(np.argmin(d))
            om, x, _ = refine(A, B, w[j], V[:, j], tol=tol)
        else:
            if i >= 2:
                t = (p - path[i - 1]) / (path[i - 1] - path[i - 2])
                if square:
                    lam = out_w[-1] ** 2 + t * (out_w[-1] ** 2 - out_w[-2] ** 2)
                    wp = np.sqrt(complex(lam))
                else:
                    wp = out_w[-1] + t * (out_w[-1] - out_w[-2])
                xp = out_x[-1] + t * (out_x[-1] - out_x[-2])
            else:
                wp, xp = out_w[-1], out_x[-1]
            if abs(wp.imag) < 1e-3 * max(abs(wp), 1e-8):
                wp = wp + 1j * nudge * max(abs(wp), 1e-6)
            om, x, _ = refine(A, B, wp, xp, tol=tol, raise_on_fail=False)
            if om is None or excluded(om) or _overlap(x, out_x[-1]) < min_overlap:
                w, V = finite_eigenpairs(A, B, vectors=True)
                ov = np.array([_overlap(V[:, k], out_x[-1]) for k in range(V.shape[1])])
                ov[excluded(w)] = -1.0
                ov[np.abs(w) > PHYSICAL_RATE_MAX * (1 + abs(wp))] = -1.0
                j = int(np.argmax(ov - 1e-3 * np.abs(w - wp) / max(abs(wp), 1e-3)))
                om, x, _ = refine(A, B, w[j], V[:, j], tol=tol)
        if abs(om.imag) <= 1e-13 * abs(om):
            om = complex(om.real, 0.0)
            x = x.real + 0j
        if om.imag < 0:
            om, x = om.conjugate(), x.conjugate()
        # keep the eigenvector continuous: fixed normalisation on its largest component
        if i == 0:
            x = x / x[int(np.argmax(np.abs(x)))]
        else:
            x = x / (np.vdot(out_x[-1], x) / np.vdot(out_x[-1], out_x[-1]))
        out_w.append(om)
        out_x.append(x)
    return out_w, out_x


class QuadraticInQ:
    """``A(q) = A0 + q A1 + q^2 A2`` (and B likewise) from three evaluations of ``build(q)``.

    With ``balanced=True`` the pencil is equilibrated once (scalings from ``build(1)``) and kept
    so for every q: eigenvalues are unchanged, eigenvectors of the original pencil are
    ``dc * y``.
    """

    def __init__(self, build, balanced: bool = True):
        Am, Bm = build(-1.0)
        A0, B0 = build(0.0)
        Ap, Bp = build(1.0)
        if balanced:
            _, _, dc = balance(Ap, Bp)
            Ab, Bb = Ap * dc[None, :], Bp * dc[None, :]
            dr = np.maximum(np.abs(Ab).max(axis=1), np.abs(Bb).max(axis=1))
            dr[dr == 0] = 1.0
            dr = 1.0 / dr
        else:
            dc = np.ones(Ap.shape[1])
            dr = np.ones(Ap.shape[0])
        S = lambda M: (dr[:, None] * M) * dc[None, :]  # noqa: E731
        self.dc = dc
        self.A = tuple(S(M) for M in (A0, (Ap - Am) / 2, (Ap + Am) / 2 - A0))
        self.B = tuple(S(M) for M in (B0, (Bp - Bm) / 2, (Bp + Bm) / 2 - B0))

    def __call__(self, q):
        q = float(q)
        A0, A1, A2 = self.A
        B0, B1, B2 = self.B
        return A0 + q * A1 + (q * q) * A2, B0 + q * B1 + (q * q) * B2


# ============================================================================ axisymmetric
def _checks(model, q, Oh, n):
    from ..models._axisymmetric import check_Oh, check_q

    return check_q(q), check_Oh(Oh), n


def _check_n(n):
    try:
        ni = int(n)
    except (TypeError, ValueError):
        raise ValueError(f"n={n!r} (Chebyshev points) must be an integer >= {N_MIN}") from None
    if ni != n or ni < N_MIN:
        raise ValueError(f"n={n!r} (Chebyshev points) is outside the admissible range: an integer >= {N_MIN}")
    return ni


def default_n(model, q, Oh) -> int:
    r"""Collocation points for ~1e-13 relative accuracy.

    The rotational part of a mode varies like :math:`I_1(lr)`, :math:`l^2 = q^2 + \omega^2/K`,
    :math:`K = \mathrm{Oh}\,\omega + 1/\alpha`: a boundary layer of width :math:`1/|l|` for soft
    or weakly viscous threads.  Measured (docs/axisymmetric.md): ``n = 12 + 0.3 |l|`` reaches
    1e-13, with :math:`\omega` estimated from the slender law.
    """
    from .exact_dispersion import slender_growth_rate

    q = np.atleast_1d(np.asarray(q, dtype=float))
    ia = model.inv_alpha
    if ia == 0.0 and Oh == 0.0:
        return 12
    if Oh == 0.0:
        # inviscid solid: beyond q_m < 1 the mode oscillates like J1(|l| r) with |l| ~ sqrt(alpha)|omega|
        # among a dense set of undamped shear waves (no unique branch, see docs); size n for the
        # growing band only, or it would grow without bound with q.
        q = np.minimum(q, 1.0)
    w = np.abs(slender_growth_rate(q, model.alpha, Oh)) + 0.02
    K = Oh * w + ia
    lmax = float(np.max(np.sqrt(q * q + w * w / K)))
    return int(min(120, max(12, math.ceil(12 + 0.3 * lmax))))


def kelvin_voigt_point(model, Oh):
    r"""The degenerate eigenvalue where :math:`K = \mathrm{Oh}\,\omega + 1/\alpha = 0` (the stress
    vanishes for every displacement): :math:`-1/(\alpha\mathrm{Oh})` for a viscous solid, where its
    shear modes accumulate; 0 for the inviscid liquid (steady vortical modes); None otherwise."""
    ia = model.inv_alpha
    if ia == 0.0:
        # liquids carry only eta (see AxisymmetricModel.operators): no degenerate point when
        # viscous; the inviscid liquid keeps its (physical) steady vortical modes at omega = 0.
        return 0.0 if Oh == 0.0 else None
    return -ia / Oh if Oh > 0 else None


def _pencil(model, Oh, n):
    cache = model.__dict__.setdefault("_pencils", {})
    key = (float(Oh), int(n))
    if key not in cache:
        if len(cache) >= 8:  # bounded: a sweep over Oh must not keep every pencil
            cache.pop(next(iter(cache)))
        cache[key] = QuadraticInQ(lambda qq: model.operators(qq, Oh, n))
    return cache[key]


def _branch(model, q, Oh, n, q_start, dq_max, tol):
    from .exact_dispersion import slender_growth_rate

    qf = q.ravel()
    order = np.argsort(qf)
    qs = qf[order]
    path = continuation_path(qs, q_start, dq_max)
    pen = _pencil(model, Oh, n)
    w0 = complex(slender_growth_rate(path[0], model.alpha, Oh)[()])
    ws, xs = track(pen, path, w0, tol=tol, exclude=kelvin_voigt_point(model, Oh), square=(Oh == 0.0))
    idx = {p: i for i, p in enumerate(path)}
    wsel = np.empty(qf.size, dtype=complex)
    xsel = np.empty((qf.size, 7 * n), dtype=complex)
    for k, qq in zip(order, qs):
        wsel[k] = ws[idx[qq]]
        xsel[k] = pen.dc * xs[idx[qq]]
    return wsel, xsel


@_blas1
def growth_rate(model, q, Oh, *, n: int | None = None, return_complex: bool = False, q_start: float = 0.02,
                dq_max: float = 0.05, tol: float = 1e-14):
    r"""Growth rate of the capillary branch of the full axisymmetric problem.

    Parameters
    ----------
    model : AxisymmetricModel
    q : float or array
        Axial wavenumbers (units :math:`1/h_0`), ``q > 0``.
    Oh : float
        Ohnesorge number, ``Oh >= 0``.
    n : int, optional
        Chebyshev points across the radius (default: :func:`default_n`), ``n >= 4``.
    return_complex : bool
        Return complex :math:`\omega` (default: its real part).
    q_start, dq_max : float
        The branch is continued from ``q_start`` with steps ``<= dq_max``.

    Returns
    -------
    float or ndarray (shape of q)

    Notes
    -----
    The capillary branch is unique in the growing band and for liquids; for viscous solids past
    the Kelvin-Voigt point :math:`-1/(\alpha\mathrm{Oh})` and for inviscid solids past
    :math:`q_m` the branch runs among shear modes and the value is an eigenvalue of the problem
    continued by eigenvector overlap (docs/axisymmetric.md, "The capillary branch").
    """
    q, Oh, _ = _checks(model, q, Oh, n)
    n = default_n(model, q, Oh) if n is None else _check_n(n)
    w, _ = _branch(model, q, Oh, n, q_start, dq_max, tol)
    w = w.reshape(q.shape)
    out = w if return_complex else w.real
    return out[()] if out.ndim == 0 else out


@_blas1
def spectrum(model, q: float, Oh: float, *, n: int | None = None, vectors: bool = False):
    """All finite eigenvalues at one wavenumber (decreasing real part), optionally with vectors."""
    qa, Oh, _ = _checks(model, q, Oh, n)
    if qa.ndim:
        raise ValueError(f"q={q!r}: spectrum takes one wavenumber (a scalar q > 0)")
    n = default_n(model, qa, Oh) if n is None else _check_n(n)
    A, B = model.operators(float(qa), Oh, n)
    return finite_eigenpairs(A, B, vectors=vectors)


@attrs.define(eq=False)
class AxisymmetricMode:
    r"""Eigenfunctions of one mode across the radius (on the collocation grid, ``r[0] = 1``).

    :math:`u_r = U\cos qz`, :math:`u_z = W\sin qz`, :math:`p = P\cos qz` (times :math:`e^{\omega t}`),
    velocity :math:`V = \omega U`, total stresses :math:`T_{rr}` (cos) and :math:`T_{rz}` (sin);
    normalised to a unit surface displacement :math:`\eta = U(1) = 1`.
    """

    q: float
    omega: complex
    r: np.ndarray
    U: np.ndarray
    W: np.ndarray
    P: np.ndarray
    Vr: np.ndarray
    Vz: np.ndarray
    Trr: np.ndarray
    Trz: np.ndarray
    n: int

    def at(self, r_new) -> dict:
        """Spectral interpolation of every field to radii ``r_new`` (parity respected)."""
        from ..spectral import radial_grid

        g = radial_grid(self.n)
        par = {"U": "odd", "W": "even", "P": "even", "Vr": "odd", "Vz": "even", "Trr": "even", "Trz": "odd"}
        return {k: g.interpolate(getattr(self, k), p, r_new) for k, p in par.items()}


@_blas1
def eigenmode(model, q: float, Oh: float, *, n: int | None = None, **kw) -> AxisymmetricMode:
    """The capillary mode at wavenumber q with its eigenfunctions (see :class:`AxisymmetricMode`)."""
    qa, Oh, _ = _checks(model, q, Oh, n)
    if qa.ndim:
        raise ValueError(f"q={q!r}: eigenmode takes one wavenumber (a scalar q > 0)")
    n = default_n(model, qa, Oh) if n is None else _check_n(n)
    w, X = _branch(model, qa.reshape(1), Oh, n, kw.get("q_start", 0.02), kw.get("dq_max", 0.05), kw.get("tol", 1e-14))
    x = X[0] / X[0][0]  # U(1) = eta = 1
    f = model.unpack(x, n)
    if model.inv_alpha == 0.0:  # a liquid carries only eta: the displacement is V / omega
        f["U"], f["W"] = f["Vr"] / w[0], f["Vz"] / w[0]
    return AxisymmetricMode(q=float(qa), omega=complex(w[0]), r=model.grid(n).r.copy(), n=n, **f)


@_blas1
def marginal_alpha(model, q, *, n: int = 24):
    r"""Neutral curve of the full model: the alpha at which wavenumber q becomes unstable.

    At :math:`\omega = 0` the viscous stress vanishes and the problem is a linear eigenproblem in
    :math:`\lambda = 1/\alpha` (:meth:`AxisymmetricModel.static_operators`); the capillary mode
    is its largest positive eigenvalue.  Independent of Oh.  ``0 < q < 1``.
    """
    from ..models._axisymmetric import check_q

    qa = check_q(q)
    if np.any(qa >= 1):
        raise ValueError(f"q={float(qa[qa >= 1].ravel()[0])!r} is outside the admissible range 0 < q < 1 (capillary cut-off)")
    n = _check_n(n)
    out = np.empty(qa.size)
    for i, qq in enumerate(qa.ravel()):
        A0, A1 = model.static_operators(qq, n)
        lam = finite_eigenpairs(A0, -A1)
        real = lam[(np.abs(lam.imag) <= 1e-9 * np.abs(lam)) & (lam.real > 0)].real
        if real.size == 0:
            raise ConvergenceError(f"marginal_alpha: no neutral mode found at q={qq}", {"eigenvalues": lam})
        out[i] = 1.0 / real.max()
    out = out.reshape(qa.shape)
    return out[()] if out.ndim == 0 else out


def cutoff(model, *, n: int = 24) -> float:
    """Largest unstable wavenumber q_m of the full model (marginal_alpha(q_m) = alpha); 0 if stable."""
    from scipy.optimize import brentq

    if math.isinf(model.alpha):
        return 1.0
    if model.alpha <= 6.0:
        return 0.0
    f = lambda x: 1.0 / marginal_alpha(model, x, n=n) - 1.0 / model.alpha  # noqa: E731
    return brentq(f, 1e-6, 1 - 1e-12, xtol=1e-14, rtol=1e-15)


@attrs.frozen
class AxisymmetricFastestMode:
    """Fastest-growing mode of the full model: q*, omega*, cut-off q_m, wavelength 2 pi/q*."""

    q: float
    omega: float
    q_m: float
    wavelength: float
    Oh: float
    alpha: float

    def to_dict(self) -> dict:
        return attrs.asdict(self)


@_blas1
def fastest_mode(model, Oh: float, *, n: int | None = None, xtol: float = 1e-10) -> AxisymmetricFastestMode:
    r"""Maximum of the growth rate over :math:`0 < q < q_m` (full model; ``eq:star`` of the slender
    law is its long-wave approximation).  In the band the capillary mode is the only growing mode,
    so each evaluation is one QZ (largest real part) refined by Newton."""
    from scipy.optimize import minimize_scalar

    from ..models._axisymmetric import check_Oh

    Oh = check_Oh(Oh)
    qm = cutoff(model)
    if qm <= 0:
        raise NoSolutionError(f"alpha={model.alpha!r}: the cylinder is stable for alpha <= 6 (no growing mode)")
    n = default_n(model, np.array([0.5 * qm]), Oh) if n is None else _check_n(n)
    pen = _pencil(model, Oh, n)

    def neg_rate(qq):
        A, B = pen(qq)
        w, V = finite_eigenpairs(A, B, vectors=True, balanced=False)
        # capillary growth rates are O(1) (< 0.35 for every alpha, Oh); larger ones are spurious
        # under-resolved modes of the viscous operator
        j = int(np.argmax(np.where(np.abs(w) < PHYSICAL_RATE_MAX, w.real, -np.inf)))
        om, _, _ = refine(A, B, w[j], V[:, j])
        return -om.real

    r = minimize_scalar(neg_rate, bounds=(1e-6 * qm, qm * (1 - 1e-9)), method="bounded", options={"xatol": xtol * qm})
    qs = float(r.x)
    return AxisymmetricFastestMode(q=qs, omega=float(-r.fun), q_m=qm, wavelength=2 * math.pi / qs, Oh=Oh,
                                   alpha=model.alpha)
