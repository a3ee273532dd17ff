r"""Linear stability of the full axisymmetric thread: growth rates, spectra, eigenmodes, fastest
mode and neutral curve from the collocation pencil of :class:`capelastic.models.AxisymmetricModel`.

*Capillary branch*: the mode that, as :math:`q \to 0`, tends to the slender law ``eq:dispersion``
(its larger root); it is continued in q from ``q_start`` and is, for :math:`0 < q < q_m`, the only
growing mode.  Where it is complex its imaginary part is taken :math:`\ge 0`.

The law enters through the model's tangent only: for an incompressible isotropic law its
linearisation about the stress-free state is that of a solid of shear modulus
:math:`G = ` ``model.shear_modulus`` (1 for every law normalised as capelastic requires), so the
onset is :math:`\alpha = 6G` and the slender start values use :math:`\alpha/G`.
"""

from __future__ import annotations

import math

import numpy as np

from ...errors import ConvergenceError, NoSolutionError
from ...numerics.eigen import (PHYSICAL_RATE_MAX, QuadraticInQ, blas1, continuation_path, finite_eigenpairs, refine,
                               track)
from ...results.modes import AxisymmetricMode, FastestMode
from ..memo import Memo

__all__ = ["growth_rate", "spectrum", "eigenmode", "fastest_mode", "marginal_alpha", "cutoff", "default_n", "onset",
           "N_MIN"]

#: Fewest collocation points accepted (the parity grid needs a few interior points).
N_MIN = 4
#: The most Chebyshev points of one dense QZ (a 4 N_MAX x 4 N_MAX pencil: about a second); a mode
#: that needs more (a wavenumber q >~ 1e3 h0^-1, far below any continuum length) is refused.
N_MAX = 400
_PENCILS = Memo(8)  # bounded: a sweep over Oh must not keep every pencil
_CUTOFFS = Memo(256)


def onset(model) -> float:
    """alpha at which the stress-free cylinder of this law becomes unstable (q -> 0): 6 G."""
    return 6.0 * model.shear_modulus


def _alpha_eff(model) -> float:
    return model.alpha / model.shear_modulus if math.isfinite(model.alpha) else math.inf


def _checks(model, q, Oh, n):
    from ...models.axisymmetric import check_Oh, check_q

    return check_q(q), check_Oh(Oh), n


def _check_n(n):
    from ...validation import check_integer

    return check_integer("n", n, N_MIN, "Chebyshev points", N_MAX)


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
    w = np.abs(slender_growth_rate(q, _alpha_eff(model), Oh)) + 0.02
    K = Oh * w + ia
    with np.errstate(over="ignore", invalid="ignore"):
        lmax = float(np.max(np.sqrt(q * q + w * w / K)))
    if not math.isfinite(lmax):
        raise ValueError(f"q={float(np.max(q))!r}, Oh={Oh!r}: the mode's radial scale overflows double precision")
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
    return _PENCILS.get((model.key, float(Oh), int(n)), lambda: QuadraticInQ(lambda qq: model.operators(qq, Oh, n)))


def _branch(model, q, Oh, n, q_start, dq_max, tol):
    from .exact_dispersion import slender_growth_rate

    qf = q.ravel()
    order = np.argsort(qf)
    qs = qf[order]
    path = continuation_path(qs, q_start, dq_max)
    pen = _pencil(model, Oh, n)
    w0 = complex(slender_growth_rate(path[0], _alpha_eff(model), Oh)[()])
    ws, xs = track(pen, path, w0, tol=tol, exclude=kelvin_voigt_point(model, Oh), square=(Oh == 0.0))
    idx = {p: i for i, p in enumerate(path)}
    wsel = np.empty(qf.size, dtype=complex)
    xsel = np.empty((qf.size, 7 * n), dtype=complex)
    for k, qq in zip(order, qs):
        wsel[k] = ws[idx[qq]]
        xsel[k] = pen.dc * xs[idx[qq]]
    return wsel, xsel


@blas1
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


@blas1
def spectrum(model, q: float, Oh: float, *, n: int | None = None, vectors: bool = False):
    """All finite eigenvalues at one wavenumber (decreasing real part), optionally with vectors."""
    qa, Oh, _ = _checks(model, q, Oh, n)
    if qa.ndim:
        raise ValueError(f"q={q!r}: spectrum takes one wavenumber (a scalar q > 0)")
    n = default_n(model, qa, Oh) if n is None else _check_n(n)
    A, B = model.operators(float(qa), Oh, n)
    return finite_eigenpairs(A, B, vectors=vectors)


@blas1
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
    return AxisymmetricMode(q=float(qa), omega=complex(w[0]), r=model.grid(n).r.copy(), n=n, **f,
                            material=model.material, parameters={**model.parameters, "Oh": Oh})


@blas1
def marginal_alpha(model, q, *, n: int = 24):
    r"""Neutral curve of the full model: the alpha at which wavenumber q becomes unstable.

    At :math:`\omega = 0` the viscous stress vanishes and the problem is a linear eigenproblem in
    :math:`\lambda = 1/\alpha` (:meth:`AxisymmetricModel.static_operators`); the capillary mode
    is its largest positive eigenvalue.  Independent of Oh.  ``0 < q < 1``.
    """
    from ...models.axisymmetric import check_q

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
    if model.alpha <= onset(model):
        return 0.0
    f = lambda x: 1.0 / marginal_alpha(model, x, n=n) - 1.0 / model.alpha  # noqa: E731
    # memoised per model identity: every full equilibrium checks its period against 2 pi / q_m
    return _CUTOFFS.get((model.key, int(n)), lambda: brentq(f, 1e-6, 1 - 1e-12, xtol=1e-14, rtol=1e-15))


@blas1
def fastest_mode(model, Oh: float, *, n: int | None = None, xtol: float = 1e-10) -> FastestMode:
    r"""Maximum of the growth rate over :math:`0 < q < q_m` (full model; ``eq:star`` of the slender
    law is its long-wave approximation).  In the band the capillary mode is the only growing mode,
    so each evaluation is one QZ (largest real part) refined by Newton."""
    from scipy.optimize import minimize_scalar

    from ...models.axisymmetric import check_Oh

    Oh = check_Oh(Oh)
    qm = cutoff(model)
    if qm <= 0:
        raise NoSolutionError(f"alpha={model.alpha!r}: the cylinder is stable for alpha <= {onset(model):.6g} "
                              "(no growing mode)")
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
    return FastestMode(q=qs, omega=float(-r.fun), q_m=qm, wavelength=2 * math.pi / qs, Oh=Oh, alpha=model.alpha,
                       base_radius=1.0, model="axisymmetric", material=model.material,
                       parameters={**model.parameters, "Oh": Oh})
