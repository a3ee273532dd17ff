"""The compiled series evaluations (capelastic.numerics.series_kernels) against independent direct
sums, and the inverse maps built on them (Newton stopped at the rounding floor)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.polynomial import chebyshev as C

import capelastic as ce
from capelastic.numerics.fourier import MirrorGrid
from capelastic.numerics.polynomials import MonotoneSeries
from capelastic.numerics.series_kernels import chebyshev_values, horner_unit_circle

EPS = np.finfo(float).eps


@settings(max_examples=40, deadline=None)
@given(K=st.integers(1, 400), P=st.integers(1, 300), seed=st.integers(0, 2**31 - 1))
def test_chebyshev_values_equal_the_trigonometric_definition(K, P, seed):
    # T_k(cos th) = cos(k th): an independent route to the same sum (not Clenshaw)
    rng = np.random.default_rng(seed)
    c = rng.standard_normal(K)
    th = rng.uniform(0.0, np.pi, P)
    direct = np.cos(np.outer(th, np.arange(K))) @ c
    got = chebyshev_values(np.cos(th), c)
    # Clenshaw's rounding is O(K eps sum|c|) (the cosine of the direct sum adds K eps |c| more)
    assert np.max(np.abs(got - direct)) <= 8 * K * EPS * np.sum(np.abs(c))
    # and the same recurrence as numpy's chebval
    assert np.max(np.abs(got - C.chebval(np.cos(th), c))) <= 4 * K * EPS * np.sum(np.abs(c))


def test_chebyshev_values_keep_the_shape_and_refuse_bad_coefficients():
    x = np.linspace(-1, 1, 12).reshape(3, 4)
    assert chebyshev_values(x, [1.0, 2.0]).shape == (3, 4)
    np.testing.assert_allclose(chebyshev_values(x, [1.0, 2.0]), 1 + 2 * x, rtol=0, atol=1e-15)
    assert float(chebyshev_values(0.5, [0.0, 0.0, 1.0])) == pytest.approx(2 * 0.25 - 1, abs=1e-16)
    with pytest.raises(ValueError, match="1-D"):
        chebyshev_values(x, np.ones((2, 2)))
    with pytest.raises(ValueError, match="non-empty"):
        chebyshev_values(x, [])


@settings(max_examples=40, deadline=None)
@given(K=st.integers(1, 120), P=st.integers(1, 200), d=st.integers(0, 2), seed=st.integers(0, 2**31 - 1))
def test_fourier_series_of_the_grid_equal_direct_sums(K, P, d, seed):
    # MirrorGrid.eval_cos / eval_sin (compiled Horner on |z| = 1) against sum_m a_m cos(m s), its
    # derivatives, and the sine series, summed term by term
    rng = np.random.default_rng(seed)
    a = rng.standard_normal(K)
    s = rng.uniform(0.0, 2 * np.pi, P)
    m = np.arange(K)
    ms = np.arange(1, K + 1)
    cos_d = [np.cos, lambda x: -np.sin(x), lambda x: -np.cos(x)][d]
    sin_d = [np.sin, np.cos, lambda x: -np.sin(x)][d]
    want_c = cos_d(np.outer(s, m)) @ (a * m**d)
    want_s = sin_d(np.outer(s, ms)) @ (a * ms**d)
    bound = 16 * K * EPS * np.sum(np.abs(a) * ms**d)
    assert np.max(np.abs(MirrorGrid.eval_cos(a, s, d) - want_c)) <= bound
    assert np.max(np.abs(MirrorGrid.eval_sin(a, s, d) - want_s)) <= bound


def test_horner_unit_circle_keeps_the_shape_and_refuses_bad_weights():
    z = np.exp(1j * np.linspace(0, 1, 6)).reshape(2, 3)
    np.testing.assert_allclose(horner_unit_circle([1.0, 2.0, 3.0], z), 1 + 2 * z + 3 * z * z, rtol=0, atol=1e-14)
    with pytest.raises(ValueError, match="1-D"):
        horner_unit_circle(np.ones((2, 2)), z)


def test_monotone_series_inverse_round_trips_to_rounding():
    # f(u) = u + 0.3 sin(u) on [0, 3] (increasing), a long series from chebfun-like sampling
    a, b = 0.0, 3.0
    x = np.cos(np.pi * np.arange(257) / 256)
    u = a + (b - a) * (x + 1) / 2
    c = C.chebfit(x, u + 0.3 * np.sin(u), 60)
    f = MonotoneSeries(c, a, b)
    uu = np.linspace(a, b, 1001)
    back = f.inverse(f(uu))
    assert np.max(np.abs(back - uu)) < 1e-13


def test_cell_inverse_map_round_trips_on_a_rebuilt_map():
    # the inverse of the discrete map (Newton stopped at the rounding floor) returns s to rounding
    # on a strongly graded map (the one of the alpha = 50 equilibrium)
    m = ce.AxisymmetricModel(ce.NeoHookean(), 50.0)
    L = 2 * math.pi / m.fastest_mode(1.0).q
    cell = m.periodic_state(L).cell
    dz = cell.dZ_of_s(np.linspace(0.0, np.pi, 101))
    assert np.max(dz) / np.min(dz) > 3  # graded, not the uniform map
    s = np.linspace(0.0, np.pi, 2001)
    back = cell.s_of_Z(cell.Z_of_s(s))
    assert np.max(np.abs(back - s)) < 1e-12
