r"""Exact dispersion relation of the axisymmetric elastic (Kelvin-Voigt) capillary thread.

An independent closed-form route to the growth rates of :mod:`capelastic.solvers.eigen`.

Kelvin-Voigt correspondence
---------------------------
Linearised about the stress-free cylinder, the stress ``eq:numstress`` of any isotropic
incompressible solid is :math:`-p\mathbf I + (\mathrm{Oh}\,\partial_t + \alpha^{-1})(\nabla\mathbf u
+ \nabla\mathbf u^T)` (units :math:`\gamma/h_0`, time :math:`\sqrt{\rho h_0^3/\gamma}`).  For a mode
:math:`e^{\omega t}` with :math:`\mathbf v = \omega\mathbf u` this is a Newtonian liquid of viscosity

.. math:: \nu(\omega) = \mathrm{Oh} + \frac{1}{\alpha\omega}, \qquad K \equiv \nu\omega = \mathrm{Oh}\,\omega + \frac1\alpha .

Viscous jet relation (Rayleigh 1892, Chandrasekhar 1961 ch. XII)
-----------------------------------------------------------------
With :math:`l^2 = q^2 + \omega/\nu` and :math:`I_1' = I_0 - I_1/x`,

.. math::
    \omega^2 + 2\nu\omega q^2\left[\frac{I_1'(q)}{I_0(q)} - \frac{2ql}{q^2+l^2}
    \frac{I_1(q)}{I_0(q)}\frac{I_1'(l)}{I_1(l)}\right]
    = \frac{q I_1(q)}{I_0(q)}(1-q^2)\frac{l^2-q^2}{l^2+q^2}.

As :math:`\omega \to 0` or :math:`\mathrm{Oh}\to\infty` the bracket is a difference of two nearly
equal numbers (:math:`l \to q`) and the relation loses all digits.  We rewrite it exactly with
:math:`y(s) = \sqrt s\, I_0(\sqrt s)/I_1(\sqrt s)` (an analytic function of :math:`s = l^2`),
:math:`R = I_1(q)/I_0(q)`, :math:`Y_0 = y(q^2) - 1` and :math:`\delta = l^2 - q^2 = \omega^2/K`:

.. math::
    H(\omega) = 2q^2K + \omega^2 - 2qRK\left[2q^2\,\frac{y(q^2+\delta) - y(q^2)}{\delta} - Y_0\right]
    - (1 - q^2)\,qR = 0 .

The divided difference is summed from the Taylor series of :math:`y` about :math:`q^2` when
:math:`|\delta|` is small (no cancellation at all; radius of convergence :math:`q^2 + j_{1,1}^2`),
and evaluated directly from Bessel functions otherwise.  Limiting forms that follow exactly:

* inviscid liquid, :math:`K = 0`: Rayleigh, :math:`\omega^2 = qR(1 - q^2)`;
* inertialess (Stokes) limit, :math:`\delta \to 0`: :math:`K = K_S(q) =
  (1-q^2)/\{2[q^2/R^2 - 1 - q^2]\}`, i.e. :math:`\omega = (K_S - 1/\alpha)/\mathrm{Oh}`
  (long waves: :math:`\omega = (1 - q^2)/(6\mathrm{Oh})` for the liquid);
* neutral curve, :math:`\omega = 0`: :math:`\alpha_m(q) = 1/K_S(q)`, independent of Oh, with
  :math:`\alpha_m \to 6` as :math:`q \to 0` (Mora et al. 2010).
"""

from __future__ import annotations

import math

import numpy as np
import scipy.special as ss

from ...errors import ConvergenceError
from ...numerics.eigen import continuation_path
from ...numerics.newton import newton

__all__ = [
    "dispersion_function", "exact_growth_rate", "rayleigh_growth_rate", "stokes_growth_rate",
    "slender_growth_rate", "marginal_alpha_exact", "exact_fastest_mode", "exact_cutoff",
]

#: The onset of the relation, lim_{q -> 0} marginal_alpha_exact(q) = 6 (Mora et al. 2010); the relation
#: is that of any isotropic incompressible law of unit shear modulus (all of capelastic's laws are
#: normalised so), see :func:`capelastic.solvers.axisymmetric.stability.onset` for a model's own.
ONSET = 6.0

#: Taylor terms of y(q^2 + delta) and of the power series of I0, I1.
_M_TAYLOR = 34


def _check(q, alpha, Oh):
    from ...models.axisymmetric import check_alpha_axisym, check_Oh, check_q

    return check_q(q), check_alpha_axisym(alpha), check_Oh(Oh)


def _ratio(q):
    """R = I1(q)/I0(q) (scaled Bessel functions: no overflow at large q)."""
    return ss.ive(1, q) / ss.ive(0, q)


def _y_taylor(s0: float, M: int = _M_TAYLOR) -> np.ndarray:
    r"""Taylor coefficients ``c_m`` of :math:`y(s_0 + \delta) = \sum_m c_m \delta^m` about real
    :math:`s_0 \ge 0`, from :math:`y = N/D` with :math:`N = 2\sum_k s^k/(4^k k!^2)` and
    :math:`D = \sum_k s^k/(4^k k!(k+1)!)` (all terms positive: no cancellation)."""
    K = int(M + 30 + 6 * math.sqrt(max(s0, 0.0)))
    k = np.arange(K)
    lg = ss.gammaln(k + 1)
    a = 2.0 * np.exp(-k * math.log(4.0) - 2 * lg)
    b = np.exp(-k * math.log(4.0) - lg - ss.gammaln(k + 2))
    # Taylor coefficients about s0: N_m = sum_k a_k C(k, m) s0^(k-m)
    m = np.arange(M)
    with np.errstate(divide="ignore"):
        ls0 = math.log(s0) if s0 > 0 else -np.inf
    km = k[None, :] - m[:, None]
    valid = km >= 0
    logC = np.where(valid, lg[None, :] - ss.gammaln(m[:, None] + 1) - ss.gammaln(np.maximum(km, 0) + 1), -np.inf)
    if s0 > 0:
        powr = np.where(valid, km * ls0, -np.inf)
    else:
        powr = np.where(km == 0, 0.0, -np.inf)
    T = np.exp(logC + powr)
    Nm = T @ a
    Dm = T @ b
    c = np.empty(M)
    for j in range(M):
        c[j] = (Nm[j] - np.dot(Dm[1:j + 1], c[j - 1::-1][:j] if j else [])) / Dm[0]
    return c


class _YDD:
    """Divided difference [y(s0 + delta) - y(s0)] / delta and its delta-derivative, for one s0 = q^2."""

    def __init__(self, q: float):
        self.q = q
        self.s0 = q * q
        self.c = _y_taylor(self.s0)
        self.y0 = self.c[0]
        # Series used for |delta| < radius/4 (radius = distance to the pole s = -j_{1,1}^2).
        self.delta_series = 0.25 * (self.s0 + ss.jn_zeros(1, 1)[0] ** 2)

    @staticmethod
    def _y_direct(s):
        x = np.sqrt(complex(s))
        if x.real < 0:
            x = -x
        i0, i1 = ss.ive(0, x), ss.ive(1, x)
        return x * i0 / i1, i0 / i1, x

    def __call__(self, delta):
        """Return (DY, dDY/ddelta)."""
        delta = complex(delta)
        if abs(delta) <= self.delta_series:
            c = self.c[1:]
            # Horner for sum c_{m+1} delta^m and its derivative
            p = 0j
            dp = 0j
            for cm in c[::-1]:
                dp = dp * delta + p
                p = p * delta + cm
            return p, dp
        y, rho_inv, x = self._y_direct(self.s0 + delta)
        dy = (2 * rho_inv + x - x * rho_inv * rho_inv) / (2 * x)  # dy/ds
        dd = (y - self.y0) / delta
        return dd, (dy - dd) / delta


def dispersion_function(omega, q: float, alpha: float, Oh: float, _ydd: _YDD | None = None):
    r"""Residual :math:`H(\omega)` of the exact relation (module docstring) and :math:`\partial H/\partial\omega`.

    Parameters
    ----------
    omega : complex
    q, alpha, Oh : float
        ``q > 0``, ``0 < alpha <= inf``, ``Oh >= 0``.

    Returns
    -------
    H, dH : complex
    """
    q = float(q)
    ia = 0.0 if math.isinf(alpha) else 1.0 / alpha
    omega = complex(omega)
    R = _ratio(q)
    rhs = (1.0 - q * q) * q * R
    K = Oh * omega + ia
    if ia == 0.0 and Oh == 0.0:
        return omega * omega - rhs, 2 * omega
    ydd = _ydd or _YDD(q)
    dK = Oh
    if ia == 0.0:
        # liquid: delta = omega/Oh, regular through omega = 0 (q = 1)
        delta = omega / Oh
        ddelta = 1.0 / Oh
    else:
        if K == 0:
            raise ZeroDivisionError("K = Oh*omega + 1/alpha = 0: the Kelvin-Voigt accumulation point")
        delta = omega * omega / K
        ddelta = (2 * omega * K - omega * omega * dK) / (K * K)
    DY, dDY = ydd(delta)
    Y0 = ydd.y0 - 1.0
    bracket = 2 * q * q * DY - Y0
    H = 2 * q * q * K + omega * omega - 2 * q * R * K * bracket - rhs
    dH = 2 * q * q * dK + 2 * omega - 2 * q * R * (dK * bracket + K * 2 * q * q * dDY * ddelta)
    return H, dH


def rayleigh_growth_rate(q):
    r"""Rayleigh's inviscid liquid jet: :math:`\omega^2 = q\,I_1(q)/I_0(q)\,(1 - q^2)` (complex sqrt,
    Im >= 0 where stable)."""
    from ...models.axisymmetric import check_q

    q = check_q(q)
    return np.sqrt((q * _ratio(q) * (1 - q * q)).astype(complex))


def _K_stokes(q):
    q = np.asarray(q, dtype=float)
    R = _ratio(q)
    return (1 - q * q) / (2 * (q * q / (R * R) - 1 - q * q))


def stokes_growth_rate(q, alpha: float, Oh: float):
    r"""Inertialess limit (``Oh -> inf``): :math:`\omega = [K_S(q) - 1/\alpha]/\mathrm{Oh}`,
    :math:`K_S = (1-q^2)/\{2[q^2 I_0^2/I_1^2 - 1 - q^2]\}` (Rayleigh 1892; the liquid's long-wave limit
    is the Stokes thread :math:`(1 - q^2)/(6\,\mathrm{Oh})`)."""
    q, alpha, Oh = _check(q, alpha, Oh)
    if Oh == 0:
        raise ValueError("Oh=0 is outside the admissible range 0 < Oh < inf of the Stokes limit")
    ia = 0.0 if math.isinf(alpha) else 1.0 / alpha
    return (_K_stokes(q) - ia) / Oh


def marginal_alpha_exact(q):
    r"""Neutral curve :math:`\alpha_m(q) = 1/K_S(q) = 2[q^2 I_0^2/I_1^2 - 1 - q^2]/(1 - q^2)`:
    wavenumber ``q`` (``0 < q < 1``) grows iff ``alpha > alpha_m(q)``; :math:`\alpha_m \to 6` as
    :math:`q \to 0`."""
    from ...models.axisymmetric import check_q

    q = check_q(q)
    if np.any(q >= 1):
        raise ValueError(f"q={float(q[q >= 1].ravel()[0])!r} is outside the admissible range 0 < q < 1 (capillary cut-off)")
    return 1.0 / _K_stokes(q)


def exact_cutoff(alpha: float) -> float:
    """Largest unstable wavenumber q_m: alpha_m(q_m) = alpha (0 if alpha <= ONSET = 6)."""
    from scipy.optimize import brentq

    from ...models.axisymmetric import check_alpha_axisym

    alpha = check_alpha_axisym(alpha)
    if math.isinf(alpha):
        return 1.0
    if alpha <= ONSET:
        return 0.0
    f = lambda x: 1.0 / marginal_alpha_exact(x)[()] - 1.0 / alpha  # noqa: E731
    return brentq(f, 1e-12, 1 - 1e-15, xtol=1e-15, rtol=1e-15)


def slender_growth_rate(q, alpha: float, Oh: float):
    r"""The paper's slender law ``eq:dispersion`` (largest root, complex):
    :math:`\omega^2 = \tfrac12[q^2(1 - 6/\alpha) - q^4] - 3\mathrm{Oh}\,q^2\omega`."""
    q, alpha, Oh = _check(q, alpha, Oh)
    ia = 0.0 if math.isinf(alpha) else 1.0 / alpha
    b = 3 * Oh * q * q
    c = -0.5 * (q * q * (1 - 6 * ia) - q ** 4)
    disc = np.sqrt((b * b - 4 * c).astype(complex))
    return (-b + disc) / 2


def _newton(f, w0, *, tol=1e-14, maxit=60, what=""):
    """Damped complex Newton on H(omega) (:func:`capelastic.numerics.newton.newton` with the analytic
    derivative): a step never jumps further than half the current scale (keeps the branch);
    converged when the step is below ``tol |omega|`` or at the rounding floor."""

    last = {}

    def H(w):
        try:
            val, der = f(w)
        except ZeroDivisionError as exc:
            raise ArithmeticError(str(exc)) from None
        last["w"], last["d"] = w, der
        return val

    def dH(w):
        if last.get("w") != w:
            H(w)
        return np.array([[last["d"]]])

    res = newton(H, complex(w0), jacobian=dH, tol=0.0, xtol=tol, relative_xtol=True, floor=1e-11,
                 max_step=lambda w: 0.5 * max(abs(w), 1e-3), maxiter=maxit, line_search=False,
                 raise_on_failure=False, what=f"exact dispersion relation {what}")
    w = complex(res.x)
    if not res.converged or not np.isfinite(w):
        raise ConvergenceError(f"exact dispersion relation: Newton did not converge {what} ({res.reason})",
                               {**res.diagnostics(), "omega": w})
    return w, res.iterations


def exact_growth_rate(q, alpha: float, Oh: float, *, guess=None, return_complex: bool = False,
                      q_start: float = 0.02, tol: float = 1e-14):
    r"""Growth rate of the capillary branch from the exact relation :math:`H(\omega) = 0`.

    Parameters
    ----------
    q : float or array
        Wavenumbers, ``q > 0``.
    alpha : float
        ``0 < alpha <= inf``.
    Oh : float
        ``Oh >= 0``.
    guess : array, optional
        Starting values (e.g. from the collocation solver); by default the branch is continued in q
        from ``q_start`` where the slender law ``eq:dispersion`` is exact to O(q^2).
    return_complex : bool
        Return complex omega (else its real part, the growth rate).

    Raises
    ------
    ConvergenceError
        If Newton fails at some q.
    """
    q, alpha, Oh = _check(q, alpha, Oh)
    shape = q.shape
    qf = q.ravel()
    ia = 0.0 if math.isinf(alpha) else 1.0 / alpha
    if ia == 0.0 and Oh == 0.0:
        out = rayleigh_growth_rate(qf)
        out = out.reshape(shape)
        return out if return_complex else out.real
    res = np.empty(qf.size, dtype=complex)
    if guess is not None:
        g = np.broadcast_to(np.asarray(guess, dtype=complex), shape).ravel()
        for i, (qi, gi) in enumerate(zip(qf, g)):
            ydd = _YDD(qi)
            res[i], _ = _newton(lambda w: dispersion_function(w, qi, alpha, Oh, ydd), gi, tol=tol,
                                what=f"at q={qi}, alpha={alpha}, Oh={Oh}")
    else:
        order = np.argsort(qf)
        qs = qf[order]
        path = continuation_path(qs, q_start, 0.02)
        prev = []
        vals = {}
        for qi in path:
            if len(prev) >= 2:
                (q1, w1), (q2, w2) = prev[-2], prev[-1]
                w0 = w2 + (w2 - w1) * (qi - q2) / (q2 - q1)
            else:
                w0 = complex(slender_growth_rate(qi, alpha, Oh)[()])
            if abs(w0.imag) < 1e-3 * max(abs(w0), 1e-8):
                w0 += 1e-6j * max(abs(w0), 1e-8)  # leaves the real axis where the pair splits
            ydd = _YDD(qi)
            w, _ = _newton(lambda w: dispersion_function(w, qi, alpha, Oh, ydd), w0, tol=tol,
                           what=f"at q={qi}, alpha={alpha}, Oh={Oh}")
            if abs(w.imag) <= 1e-13 * abs(w):
                w = complex(w.real, 0.0)
            w = complex(w.real, abs(w.imag))
            prev.append((qi, w))
            vals[qi] = w
        res[order] = [vals[x] for x in qs]
    res = res.reshape(shape)
    return res if return_complex else res.real


def exact_fastest_mode(alpha: float, Oh: float, *, xtol: float = 1e-10):
    """(q*, omega*, q_m) of the exact relation: maximum growth rate over 0 < q < q_m."""
    from scipy.optimize import minimize_scalar

    from ...errors import NoSolutionError

    _check(1.0, alpha, Oh)
    qm = exact_cutoff(alpha)
    if qm <= 0:
        raise NoSolutionError(f"alpha={alpha!r}: the cylinder is stable for alpha <= 6 (no growing mode)")
    w_at = lambda x: -exact_growth_rate(x, alpha, Oh)[()]  # noqa: E731
    r = minimize_scalar(w_at, bounds=(1e-6 * qm, qm * (1 - 1e-9)), method="bounded",
                        options={"xatol": xtol * qm})
    return float(r.x), float(-r.fun), qm
