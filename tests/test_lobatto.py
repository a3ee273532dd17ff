"""The axial bases of the full axisymmetric cell: the Legendre-Gauss-Lobatto grid (numerics/lobatto.py)
and the full-period Fourier grid (numerics/fourier.PeriodicGrid) -- exactness of their rules and
operators, their ends, and the interface they share with the mirror Fourier grid."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.polynomial import legendre as Lg

from capelastic.numerics.fourier import MirrorGrid, PeriodicGrid
from capelastic.numerics.lobatto import LobattoGrid, lobatto_nodes


@pytest.mark.parametrize("N", [4, 9, 24, 64])
def test_quadrature_is_exact_to_degree_2N_minus_1(N):
    x, w, _ = lobatto_nodes(N)
    for k in range(2 * N):
        exact = 0.0 if k % 2 else 2.0 / (k + 1)
        assert np.dot(w, x**k) == pytest.approx(exact, abs=1e-13)
    # and not beyond: the rule gives 2/N for the integral 2/(2N + 1) of P_N^2 (it is not Gauss)
    PN = Lg.legval(x, np.eye(N + 1)[N])
    assert np.dot(w, PN**2) == pytest.approx(2.0 / N, rel=1e-12)


@pytest.mark.parametrize("N", [6, 32, 128])
def test_derivative_matrix_is_exact_for_polynomials(N):
    g = LobattoGrid(N, right="mirror")
    rng = np.random.default_rng(N)
    c = rng.standard_normal(N + 1)
    f = Lg.legval(g.x, c)
    df = Lg.legval(g.x, Lg.legder(c)) * (2 / np.pi)  # d/ds = (2/pi) d/dx
    assert np.abs(g.D @ f - df).max() < 1e-11 * N**2 * np.abs(df).max()
    assert np.abs(g.D @ np.ones(N + 1)).max() < 1e-12 * N**2  # the negative-sum rule


def test_series_round_trip_and_off_grid_evaluation():
    g = LobattoGrid(40, right="clamp")
    s = np.linspace(0.0, np.pi, 37)
    f = lambda s: np.exp(np.cos(s)) * np.sin(0.5 * s)  # noqa: E731
    fp = lambda s: np.exp(np.cos(s)) * (-np.sin(s) * np.sin(0.5 * s) + 0.5 * np.cos(0.5 * s))  # noqa: E731
    c = g.series(f(g.s))
    assert np.abs(g.evaluate(c, g.s) - f(g.s)).max() < 1e-14
    assert np.abs(g.evaluate(c, s) - f(s)).max() < 1e-12  # entire function: spectral
    assert np.abs(g.evaluate(c, s, 1) - fp(s)).max() < 1e-10
    # coefficients along the last axis broadcast against s, as the Fourier grid's
    cc = np.stack([c, 2 * c])[:, None, :]
    ss = np.tile(s, (2, 1))
    assert np.allclose(g.evaluate(cc, ss), np.stack([f(s), 2 * f(s)]), atol=1e-12)


def test_ends_of_the_fields():
    """b at the clamped end is the given end value; w vanishes at both ends; a mirror end keeps b free."""
    gc, gm = LobattoGrid(12, right="clamp"), LobattoGrid(12, right="mirror")
    assert list(gc.even_nodes) == list(range(12)) and list(gm.even_nodes) == list(range(13))
    assert list(gc.odd_nodes) == list(range(1, 12)) == list(gm.odd_nodes)
    vals = np.linspace(0.3, 0.7, 12)
    cb = gc.even_series(vals, end=0.5)
    assert gc.evaluate(cb, np.pi) == pytest.approx(0.5, abs=1e-14)
    assert np.allclose(gc.even_values(cb), vals, atol=1e-14)
    cw = gc.odd_series(np.sin(gc.s[1:12]) ** 2)
    assert abs(gc.evaluate(cw, 0.0)) < 1e-15 and abs(gc.evaluate(cw, np.pi)) < 1e-14
    V, D = gc.clamped
    assert V[-1] == 1.0 and np.all(V[:-1] == 0.0) and np.allclose(D, gc.D[:, -1])
    assert gm.clamped is None


def test_discrete_map_integral_and_pressure_modes():
    g = LobattoGrid(16)
    dZ = 1.0 + 0.3 * np.cos(g.s) ** 2
    c = g.metric_series(dZ)
    # the integral of the interpolant at the nodes equals the Lobatto rule's partial sums at pi
    assert g.map_Z(c, np.pi) == pytest.approx(np.dot(g.weights, dZ), rel=1e-14)
    exact = lambda s: s + 0.3 * (s / 2 + np.sin(2 * s) / 4)  # noqa: E731
    assert np.abs(g.map_Z(c, g.s) - exact(g.s)).max() < 1e-12
    P = g.pressure_values(15)  # P_0 .. P_{N-2}
    assert P.shape == (17, 15) and np.allclose(P[:, 0], 1.0)
    assert np.allclose(g.pressure_coefficients(P @ np.arange(15.0), 15), np.arange(15.0), atol=1e-11)


def test_same_interface_as_the_mirror_fourier_grid():
    """Every method the cell and its fields use exists on both grids and means the same."""
    names = ("even_nodes", "odd_nodes", "clamped", "full_even", "full_odd", "even_series", "odd_series",
             "nodal_series", "even_values", "odd_values", "eval_even", "eval_odd", "pressure_values",
             "pressure_coefficients", "metric_series", "map_Z", "map_dZ", "filter_factors", "Ie", "De", "Eo", "Do",
             "s", "weights", "N", "span")
    for g in (MirrorGrid(10), LobattoGrid(10), PeriodicGrid(10)):
        for n in names:
            assert hasattr(g, n), (g, n)
        assert np.sum(g.weights) == pytest.approx(g.span, rel=1e-14)
        f = np.cos(g.s) ** 2
        c = g.even_series(f[g.even_nodes], end=f[-1])
        assert np.allclose(g.even_values(c), f[g.even_nodes], atol=1e-13)
        w = np.sin(g.s) * np.cos(g.s) ** 2
        cw = g.odd_series(w[g.odd_nodes])
        assert np.allclose(g.odd_values(cw), w[g.odd_nodes], atol=1e-13)


@pytest.mark.parametrize("kw,match", [(dict(N=3), "N=3"), (dict(N=8, right="free"), "right")])
def test_bad_input(kw, match):
    with pytest.raises(ValueError, match=match):
        LobattoGrid(**kw)


def test_full_period_grid_series_and_map():
    """PeriodicGrid: exact for trigonometric polynomials of degree N (values, derivatives, the map
    integral), no parity assumed."""
    g = PeriodicGrid(6)
    f = lambda s: 0.3 + np.cos(s) - 0.5 * np.sin(2 * s) + 0.2 * np.sin(6 * s)  # noqa: E731
    fp = lambda s: -np.sin(s) - np.cos(2 * s) + 1.2 * np.cos(6 * s)  # noqa: E731
    F = lambda s: 0.3 * s + np.sin(s) + 0.25 * (np.cos(2 * s) - 1) - 0.2 / 6 * (np.cos(6 * s) - 1)  # noqa: E731
    c = g.series(f(g.s))
    ss = np.linspace(0.0, 2 * np.pi, 41)
    assert np.abs(g.evaluate(c, ss) - f(ss)).max() < 1e-13
    assert np.abs(g.evaluate(c, ss, 1) - fp(ss)).max() < 1e-12
    assert np.abs(g.D @ f(g.s) - fp(g.s)).max() < 1e-12
    assert np.abs(g.map_Z(c, ss) - F(ss)).max() < 1e-13
    assert list(g.wavenumber[:5]) == [0, 1, 1, 2, 2]


@pytest.mark.parametrize("ends,basis,match", [("free", None, "ends"), ("clamp", "fourier", "basis"),
                                              ("none", "lobatto", "basis"), ("mirror", "chebyshev", "basis")])
def test_no_grid_for_the_pair_is_a_clear_error(ends, basis, match):
    from capelastic.models.axisymmetric_cell import axial_basis

    with pytest.raises(ValueError, match=match):
        axial_basis(ends, basis)
    assert axial_basis("clamp") == "lobatto" and axial_basis("none") == "fourier" and axial_basis("mirror") == "fourier"
