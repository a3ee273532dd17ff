r"""Stresses of an axisymmetric deformation derived from W alone.

The mapping :math:`r = r(R, Z)`, :math:`\theta = \Theta`, :math:`z = z(R, Z)` has the deformation
gradient (paper, section "Numerical method")

.. math:: \mathbf F = r_R\,\mathbf e_r\mathbf e_r + r_Z\,\mathbf e_r\mathbf e_z
          + z_R\,\mathbf e_z\mathbf e_r + z_Z\,\mathbf e_z\mathbf e_z + (r/R)\,\mathbf e_\theta\mathbf e_\theta .

For an incompressible isotropic material with :math:`W(I_1, I_2)` the Cauchy stress is
:math:`\boldsymbol\sigma = -p\mathbf I + 2 W_1 \mathbf B - 2 W_2 \mathbf B^{-1}`, the first
Piola-Kirchhoff stress :math:`\mathbf P = \boldsymbol\sigma \mathbf F^{-T}` and Eshelby's
energy-momentum tensor :math:`\boldsymbol\Pi = \mathbf F^T \mathbf P - W \mathbf I`
(equation ``eshelby``).  Components are ordered (r, theta, z) in the current and
(R, Theta, Z) in the reference configuration.
"""

from __future__ import annotations

import sympy as sp

from ._base import I1, I2, Material


def axisymmetric_gradient(rR, rZ, zR, zZ, r_over_R) -> sp.Matrix:
    """Deformation gradient of an axisymmetric map, rows (r, theta, z), columns (R, Theta, Z)."""
    return sp.Matrix([[rR, 0, rZ], [0, r_over_R, 0], [zR, 0, zZ]])


def stresses(material: Material, F: sp.Matrix, p: sp.Symbol):
    """Return ``(sigma, P, Pi, W)`` for the deformation gradient ``F`` and pressure ``p``.

    ``sigma`` is Cauchy (current), ``P`` first Piola-Kirchhoff, ``Pi`` Eshelby; all in units of mu.
    """
    W = material.energy_expr()
    W1, W2 = sp.diff(W, I1), sp.diff(W, I2)
    B = F * F.T
    C = F.T * F
    i1 = C.trace()
    i2 = (i1**2 - (C * C).trace()) / 2
    sub = {I1: i1, I2: i2}
    Binv = B.inv()
    sigma = -p * sp.eye(3) + 2 * W1.subs(sub) * B - 2 * W2.subs(sub) * Binv
    P = sigma * F.inv().T
    Wv = W.subs(sub)
    Pi = F.T * P - Wv * sp.eye(3)
    return sigma, P, Pi, Wv
