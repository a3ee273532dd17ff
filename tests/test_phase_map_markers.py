"""The time-stepped markers of the phase map read bead tops and string radii between grid nodes."""

from __future__ import annotations

import numpy as np
import pytest

from capelastic.studies.phase_map import located_extremum


@pytest.mark.parametrize("offset", [0.0, 0.23, 0.5, 0.81])
def test_located_extrema_of_a_periodic_profile_between_the_nodes(offset):
    """A bead-like periodic profile h = 1 + 0.8 cos(k z) + 0.2 cos(2 k z) (four periods on 256
    cells, the phase map's markers) with its extrema at any position relative to the nodes: the
    located values agree with the exact 2.0 and 0.4 to 1e-6 (the quartic's O(dz^4)), while the grid
    values are off by up to h'' dz^2 / 8 (1.9e-3 here, 5.6e-4 at offset 0.23), and the located
    values never lie inside the grid's."""
    M, periods = 256, 4
    L = 100.0
    dz = L / M
    k = 2 * np.pi * periods / L
    z = (np.arange(M) + 0.5) * dz - offset * dz  # cell centres, shifted against the extrema
    h = 1 + 0.8 * np.cos(k * z) + 0.2 * np.cos(2 * k * z)
    exact_max, exact_min = 2.0, 1 - 0.8 + 0.2  # at k z = 0 and at k z = pi (cos 2kz = 1 there too)
    i_max = [i for i in range(M) if h[i] >= h[i - 1] and h[i] > h[(i + 1) % M]]  # a tie counted once
    assert len(i_max) == periods
    tops = [located_extremum(h, i, "max") for i in i_max]
    bottom = located_extremum(h, int(np.argmin(h)), "min")
    assert max(abs(t - exact_max) for t in tops) < 1e-6
    assert abs(bottom - exact_min) < 1e-6
    assert all(t >= h[i] for t, i in zip(tops, i_max)) and bottom <= h.min()
    if offset not in (0.0, 0.5):  # the nodes miss the extrema: the grid values are visibly off
        assert exact_max - max(h) > 3e-4


def test_located_extremum_falls_back_to_the_sample_on_a_flat_top_and_checks_its_kind():
    h = np.ones(16)
    assert located_extremum(h, 3, "max") == 1.0 and located_extremum(h, 3, "min") == 1.0
    with pytest.raises(ValueError, match="kind"):
        located_extremum(h, 3, "top")
