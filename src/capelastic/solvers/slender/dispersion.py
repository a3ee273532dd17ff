r"""Linear stability of a uniform slender thread (paper, "Fastest growing wavelength").

The slender equations ``eq:mass`` and ``eq:momentum`` (dimensionless: lengths :math:`h_0`, time
:math:`\sqrt{\rho h_0^3/\gamma}`),

.. math::

    \partial_t h^2 + (h^2 v)' = 0, \qquad
    \partial_t v + v v' = -\bar p' + 3\,\mathrm{Oh}\,\frac{(h^2 v')'}{h^2},
    \qquad \bar p = \kappa + \frac{E'(h)}{2h},

linearised about a uniform state :math:`h = h_b = \lambda_0^{-1/2}` (axial pre-stretch
:math:`\lambda_0`), :math:`v = 0`, with perturbations :math:`\propto e^{\omega t + i q z}`, give
for *any* material and surface energy (:func:`dispersion_expr` derives it with sympy)

.. math::

    \omega^2 + \beta\,\mathrm{Oh}\,q^2\omega = \frac{q^2 h_b}{2}\,[K + c\,q^2],
    \qquad K = -P'(h_b), \quad c = \partial\bar p/\partial h''\big|_{h_b},

with the Trouton coefficient :math:`\beta = 3` of the model's dissipation function
(:meth:`SlenderModel.linearisation`).  For the paper's surface energy :math:`c = -1` and
:math:`K = h_b^{-2}(1 - \alpha_s(h_b)/\alpha)` with the spinodal function
:math:`\alpha_s(h) = (h w'' - w')/2`; for the stress-free neo-Hookean cylinder (:math:`h_b = 1`,
:math:`\alpha_s = 6`) this is ``eq:dispersion``.  The unstable band is
:math:`0 < q < q_m = \sqrt{-K/c}` and the fastest mode (``eq:star`` generalised, from
:math:`\partial\omega/\partial q^2 = 0`) is

.. math:: q^{*2} = \frac{K}{\beta\,\mathrm{Oh}\sqrt{-2c/h_b} - 2c}
          \qquad\Big(= \frac{K}{2 + 3\,\mathrm{Oh}\sqrt{2/h_b}}\ \text{for } c = -1\Big).

:func:`linear_spectrum` computes the same numbers independently: the eigenvalues of the Jacobian of
the semi-discrete finite-volume equations used by the time stepper
(:mod:`capelastic.solvers.timestepping`) on one periodic wavelength, extrapolated to zero grid
spacing (Richardson / Romberg, the scheme being second order in space).
"""

from __future__ import annotations

import math

import numpy as np
import sympy as sp

from ...errors import NoSolutionError
from ...results.modes import FastestMode, LinearSpectrum
from ...validation import check_Oh, real_array
from ..memo import Memo

__all__ = ["growth_rate", "fastest_mode", "onset", "linear_spectrum", "dispersion_expr", "FastestMode",
           "LinearSpectrum", "check_Oh"]

_LIN = Memo(1024)


def _lin(model) -> dict:
    """The model's linearisation about its base state (memoised per parameter set)."""
    return _LIN.get(model.key, model.linearisation)


def dispersion_expr(model, omega=None, q=None, Oh=None) -> sp.Expr:
    r"""Dispersion relation :math:`D(\omega, q, \mathrm{Oh}) = 0` derived with sympy.

    Linearises ``eq:mass`` and ``eq:momentum`` (with the model's :math:`\bar p(h, h', h'')`,
    i.e. the full curvature and the material's :math:`w(h)`) about :math:`h = h_b`, :math:`v=0`
    for :math:`h^2 = h_b^2 + \epsilon a e^{\omega t + iqz}`, :math:`v = \epsilon b e^{\omega t + iqz}`,
    and returns the determinant of the 2x2 system for :math:`(a, b)`, normalised so that the
    coefficient of :math:`\omega^2` is 1.  The base radius enters through the symbol ``h``
    (module :mod:`capelastic.models._slender`); substitute ``h -> model.base_radius``.
    """
    from ...models.slender import h, hp, hpp

    omega = omega if omega is not None else sp.Symbol("omega")
    q = q if q is not None else sp.Symbol("q", positive=True)
    Oh = Oh if Oh is not None else sp.Symbol("Oh", nonnegative=True)
    eps, a, b, z = sp.symbols("epsilon a b z")
    hb = sp.Symbol("h_b", positive=True)
    # Perturbed fields; the exponential factor e^{omega t + i q z} is carried explicitly.
    ph = sp.exp(sp.I * q * z)
    A = hb**2 + eps * a * ph
    hh = sp.sqrt(A)
    v = eps * b * ph
    # d/dt acts on the perturbation amplitude as multiplication by omega.
    mass = omega * eps * a * ph + sp.diff(A * v, z)
    pbar = model.pressure_expr.subs({hpp: sp.diff(hh, z, 2), hp: sp.diff(hh, z)}, simultaneous=True).subs(h, hh)
    mom = omega * v + v * sp.diff(v, z) + sp.diff(pbar, z) - 3 * Oh * sp.diff(A * sp.diff(v, z), z) / A
    # O(epsilon) part, divided by the common factor e^{iqz}
    lin = [sp.expand(sp.powsimp(sp.diff(e, eps).subs(eps, 0) / ph)) for e in (mass, mom)]
    M = sp.Matrix([[sp.diff(e, a), sp.diff(e, b)] for e in lin])
    det = sp.expand(M.det())
    lead = det.coeff(omega, 2)
    out = sp.expand(det / lead)
    if model._rational:
        out = sp.collect(sp.expand(sp.cancel(out)), [omega, q])
    return out.subs(hb, h)


def growth_rate(model, q, Oh):
    r"""Growth rate :math:`\omega(q)` of the unstable branch (``eq:dispersion`` generalised).

    Parameters
    ----------
    model : SlenderModel
        Material, surface energy, alpha and pre-stretch (base radius :math:`h_b`).
    q : float or array
        Wavenumber(s) in units of :math:`1/h_0`.
    Oh : float
        Ohnesorge number, ``Oh >= 0``.

    Returns
    -------
    float or ndarray
        The larger real part of the two roots of
        :math:`\omega^2 + \beta\mathrm{Oh}q^2\omega - d = 0`,
        :math:`d = \tfrac{q^2h_b}{2}[K + c q^2]`: positive for :math:`0<q<q_m`, zero at
        :math:`q = 0, q_m`, negative where stable.
    """
    Oh = check_Oh(Oh)
    qa = real_array("q", q)
    if not np.all(np.isfinite(qa)):
        raise ValueError(f"q={q!r} must be finite wavenumbers")
    lin = _lin(model)
    hb, K, c, beta = lin["h_b"], lin["K"], lin["c"], lin["beta"]
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):  # overflow: refused below
        q2 = qa * qa
        bcoef = beta * Oh * q2
        d = 0.5 * q2 * hb * (K + c * q2)
        disc = bcoef * bcoef + 4.0 * d
        sq = np.sqrt(np.maximum(disc, 0.0))
        # 2d/(b + sqrt(b^2 + 4d)): the root without cancellation (large Oh, q near 0 or q_m)
        real_root = np.where(bcoef + sq > 0, 2.0 * d / (bcoef + sq), 0.0)
        out = np.where(disc >= 0, real_root, -0.5 * bcoef)
    out = np.where(q2 == 0, 0.0, out)
    if not np.all(np.isfinite(out)):  # q^2 or Oh q^2 beyond the float range
        bad = qa[~np.isfinite(np.broadcast_to(out, qa.shape))].ravel()
        raise ValueError(f"q={float(bad[0])!r}, Oh={Oh!r}: the growth rate overflows double precision "
                         "(q^2, Oh q^2 beyond 1e308); admissible |q| and Oh q^2 below ~1e150")
    return float(out) if out.ndim == 0 else out


def fastest_mode(model, Oh) -> FastestMode:
    r"""Fastest-growing wavenumber :math:`q^{*2} = K/(\beta\mathrm{Oh}\sqrt{-2c/h_b} - 2c)`.

    Closed form (``eq:star`` for :math:`h_b = 1`, neo-Hookean, :math:`c = -1`, :math:`\beta = 3`),
    from :math:`\partial\omega/\partial q^2 = 0` in the quadratic dispersion relation.

    Raises
    ------
    NoSolutionError
        If the thread is stable, :math:`\alpha \le \alpha_s(h_b)` (:math:`K \le 0`).
    """
    Oh = check_Oh(Oh)
    lin = _lin(model)
    hb, K, c, beta = lin["h_b"], lin["K"], lin["c"], lin["beta"]
    if not (K > 0 and c < 0):
        a_s = float(model.spinodal(hb))
        raise NoSolutionError(
            f"alpha={model.alpha!r} <= alpha_s(h_b)={a_s:.12g} (base radius h_b={hb:.6g}): the uniform "
            "thread is linearly stable, there is no fastest-growing mode; unstable for alpha > alpha_s(h_b)")
    qs = math.sqrt(K / (beta * Oh * math.sqrt(-2.0 * c / hb) - 2.0 * c))
    if not (qs > 0 and math.isfinite(2 * math.pi / qs)):
        raise ValueError(f"Oh={Oh!r}: the fastest wavenumber q* ~ Oh^(-1/2) underflows double precision "
                         f"(q* = {qs!r}); admissible Oh below ~1e300")
    om = growth_rate(model, qs, Oh)
    return FastestMode(q=qs, omega=float(om), q_m=math.sqrt(-K / c), wavelength=2 * math.pi / qs, Oh=Oh,
                       alpha=model.alpha, base_radius=hb, model="slender", material=model.material,
                       parameters={**model.parameters, "Oh": Oh})


def onset(material, prestretch: float = 1.0) -> float:
    r"""Onset :math:`\alpha_s(h_b)` of the instability of a thread pre-stretched by ``prestretch``.

    The uniform thread of radius :math:`h_b = \lambda_0^{-1/2}` is unstable iff
    :math:`\alpha > \alpha_s(h_b)`; neo-Hookean: :math:`\alpha_s = 2h^{-3} + 4h^3`, i.e. 6 without
    stretch and the minimum :math:`\sqrt{32}` at :math:`h_b = 2^{-1/6}`.  ``material`` may also be an
    energy or a model (its material and surface energy are used).
    """
    from ...models import SlenderModel

    if isinstance(material, SlenderModel):
        m = material.with_parameters(alpha=1.0, prestretch=prestretch)
    else:
        m = SlenderModel(material, 1.0, prestretch=prestretch)  # alpha drops out of alpha_s
    return float(m.spinodal(m.base_radius))


# --------------------------------------------------------------------------- numerical spectrum
def _mode_eigenvalue(model, q, Oh, n):
    """Eigenvalues on one wavelength with n cells; the branch of the wavenumber-q mode."""
    import scipy.linalg as sla

    from ...models.slender_dynamics import SlenderDynamics

    L = 2 * math.pi / q
    disc = SlenderDynamics(model, L, n, "periodic")
    y0 = disc.uniform_state()
    J = disc.jacobian_dense(y0, Oh)
    M = np.eye(J.shape[0])  # the finite-volume system is explicit in time: mass matrix I
    w, V = sla.eig(J, M)
    # The wavenumber-q eigenvectors are pure first harmonics: pick those by their A-component.
    zc = disc.zc
    Va = V[:n, :]
    e1 = np.exp(-1j * q * zc)
    # |first Fourier coefficient| / |A-part|: sqrt(n) for a pure e^{iqz}, sqrt(n/2) for cos, 0 else
    proj = np.abs(e1 @ Va) / np.maximum(np.linalg.norm(Va, axis=0), 1e-300)
    cand = np.where(proj > 0.5 * np.sqrt(n))[0]
    if cand.size == 0:
        raise RuntimeError("no eigenvector with the wavenumber of the domain was found")
    k = cand[np.argmax(w[cand].real)]
    return w[k].real, w


def linear_spectrum(model, q, Oh, n=(32, 64, 128)) -> LinearSpectrum:
    r"""Growth rate from the eigenvalues of the discretised, linearised equations of motion.

    The finite-volume equations of the time stepper (same residual, same sympy-derived and
    numba-compiled Jacobian) are linearised about the uniform state on a periodic domain of one
    wavelength :math:`2\pi/q`, and the eigenproblem :math:`J x = \omega M x` (``M = I``) is solved
    with :func:`scipy.linalg.eig`.  The eigenvector of the wavenumber-q mode is identified by its
    first Fourier coefficient.  The spatial error is an even power series in the grid spacing, so
    Romberg extrapolation over the grids ``n`` (each twice the previous) removes the
    :math:`\Delta z^2, \Delta z^4, \dots` terms.

    Parameters
    ----------
    q : float
        Wavenumber, ``q > 0``.
    Oh : float
        Ohnesorge number.
    n : int or sequence of int
        Cells per wavelength (a sequence of doublings for extrapolation; one int: no extrapolation).
    """
    Oh = check_Oh(Oh)
    q = float(q)
    if not (math.isfinite(q) and q > 0):
        raise ValueError(f"q={q!r} is outside the admissible range 0 < q < inf")
    ns = np.atleast_1d(np.asarray(n, dtype=int))
    if np.any(ns < 8):
        raise ValueError(f"n={n!r}: at least 8 cells per wavelength are needed")
    if ns.size > 1 and not np.all(ns[1:] == 2 * ns[:-1]):
        raise ValueError(f"n={n!r}: grids for extrapolation must double (e.g. 32, 64, 128, 256)")
    om = []
    w_last = None
    for nn in ns:
        o, w_last = _mode_eigenvalue(model, q, Oh, int(nn))
        om.append(o)
    om = np.asarray(om)
    # Romberg: error = c2 dz^2 + c4 dz^4 + ...
    T = list(om)
    for k in range(1, len(T)):
        f = 4.0**k
        T = [(f * T[i + 1] - T[i]) / (f - 1) for i in range(len(T) - 1)]
    ex = float(T[0])
    order = float("nan")
    if ns.size >= 3:
        err = np.abs(om[:-1] - ex)
        good = err > 0
        if good.sum() >= 2:
            # err ~ dz^p with dz = L/n: slope of log err against log(1/n)
            order = float(np.polyfit(np.log(1.0 / ns[:-1][good]), np.log(err[good]), 1)[0])
    return LinearSpectrum(q=q, Oh=Oh, omega=ex, omega_n=om, ns=ns, eigenvalues=w_last, order=order,
                          material=model.material, parameters={**model.parameters, "Oh": Oh})
