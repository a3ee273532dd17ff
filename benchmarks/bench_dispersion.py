"""Benchmark: growth rate of the slender thread, closed form against the numerical spectrum.

growth_rate (closed form, vectorised) versus linear_spectrum (eigenvalues of the discretised,
linearised finite-volume equations on one wavelength, Romberg-extrapolated) and, as the baseline
a user would write, a plain dense eigen-solve (scipy.linalg.eig) of a collocated second-order
finite-difference linearisation on the same periodic wavelength (no extrapolation).
Case: neo-Hookean alpha = 50, Oh = 1, at q* and 0.5 q*; and Gent(Jm=6), alpha = 30, prestretch 1.3.

Run:  .venv/bin/python benchmarks/bench_dispersion.py
"""

from __future__ import annotations

import math
import time

import numpy as np
import scipy.linalg as sla

import capelastic as ce


def baseline_fd(q, Oh, alpha, n):
    """Dense eig of the collocated FD linearisation (neo-Hookean, h_b = 1), branch of wavenumber q."""
    L = 2 * math.pi / q
    dz = L / n
    I = np.eye(n)
    D1 = (np.roll(I, 1, axis=1) - np.roll(I, -1, axis=1)) / (2 * dz)
    D2 = (np.roll(I, 1, axis=1) - 2 * I + np.roll(I, -1, axis=1)) / dz**2
    # linearised: h_t = -v'/2, v_t = -pbar_1' + 3 Oh v'', pbar_1 = -(h + h'') + (4 + 2) h / alpha
    P = -I - D2 + 6.0 / alpha * I
    J = np.block([[np.zeros((n, n)), -0.5 * D1], [-D1 @ P, 3 * Oh * D2]])
    w, V = sla.eig(J)
    # the wavenumber-q branch: eigenvectors whose h-part is a first harmonic (2q, 3q, ... also grow)
    z = np.arange(n) * dz
    proj = np.abs(np.exp(-1j * q * z) @ V[:n]) / np.maximum(np.linalg.norm(V[:n], axis=0), 1e-300)
    sel = proj > 0.5 * math.sqrt(n)
    return w[sel].real.max()


def main():
    cases = [(ce.NeoHookean(), 50.0, 1.0, 1.0, 1.0), (ce.NeoHookean(), 50.0, 1.0, 1.0, 0.5),
             (ce.Gent(Jm=6.0), 30.0, 1.3, 0.5, 1.0)]
    print(f"{'case':>28} {'omega (closed form)':>20} {'t/us':>8} {'|spectrum - closed|':>20} {'t/s':>7}"
          f" {'|FD eig - closed|':>18} {'t/s':>7}")
    for mat, alpha, ps, Oh, qf in cases:
        m = ce.SlenderModel(mat, alpha, prestretch=ps)
        q = m.fastest_mode(Oh).q * qf
        m.growth_rate(q, Oh)
        m.linear_spectrum(q, Oh, n=(16, 32))  # compile / load kernels
        t0 = time.perf_counter()
        for _ in range(1000):
            w = m.growth_rate(q, Oh)
        tc = (time.perf_counter() - t0) / 1000 * 1e6
        t0 = time.perf_counter()
        s = m.linear_spectrum(q, Oh)
        ts = time.perf_counter() - t0
        if isinstance(mat, ce.NeoHookean) and ps == 1.0:
            t0 = time.perf_counter()
            wb = baseline_fd(q, Oh, alpha, 256)
            tb = time.perf_counter() - t0
            base = f"{abs(wb - w):18.2e} {tb:7.3f}"
        else:
            base = f"{'-':>18} {'-':>7}"
        name = f"{type(mat).__name__} a={alpha:g} ps={ps:g} q={q:.4f}"
        print(f"{name:>28} {w:20.14f} {tc:8.1f} {abs(s.omega - w):20.2e} {ts:7.3f} {base}")
        print(f"{'':>28} grids n={list(s.ns)}: errors {np.abs(s.omega_n - w)}, observed order {s.order:.2f}")
    # vectorised closed form over a dense q grid
    m = ce.SlenderModel(ce.NeoHookean(), 50.0)
    q = np.linspace(0, 1, 100_000)
    t0 = time.perf_counter()
    m.growth_rate(q, 1.0)
    print(f"growth_rate on 1e5 wavenumbers: {time.perf_counter() - t0:.4f} s")


if __name__ == "__main__":
    main()
