"""Benchmark: full axisymmetric dispersion curve omega(q), 200 wavenumbers, to 1e-10 relative.

Run:  OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/bench_axisymmetric_dispersion.py [docs/img/axisym_convergence.png]

Compares, in the same run and for the paper's Fig. 4 case (neo-Hookean, alpha = 10, Oh = 1,
q in [0.005, 0.95]):

* capelastic's Chebyshev-collocation eigen solver (``AxisymmetricModel.growth_rate``: one QZ, then
  Newton on the bordered pencil along q), cold (first call: sympy + kernel + pencil) and warm;
* capelastic's closed form (``exact_growth_rate``: Newton on the cancellation-free relation);
* baseline 1, what a user would write for the eigenproblem: the same equations on a plain
  second-order finite-difference radial grid, dense ``scipy.linalg.eig`` at every q, eigenvalue
  nearest the slender law (timed on 10 of the 200 q, scaled to 200);
* baseline 2, what a user would write for the closed form: ``mpmath.findroot`` on the textbook
  Chandrasekhar relation (30 digits) from the slender guess (timed on 20 of the 200, scaled).

Reference: the closed form (agreement with mpmath checked).  Also: error against the number of
Chebyshev points n (table + PNG).
"""

import argparse
import os
import tempfile
import time

# A private, empty kernel cache: the "cold" timing really compiles (and no one else's cache is touched).
os.environ["CAPELASTIC_CACHE_DIR"] = tempfile.mkdtemp(prefix="capelastic-bench-")

import numpy as np
import scipy.linalg as sl

import capelastic as ce
from capelastic import codegen
from capelastic.models.axisymmetric import AxisymmetricModel
from capelastic.solvers.axisymmetric.stability import default_n
from capelastic.solvers.axisymmetric.exact_dispersion import exact_growth_rate, slender_growth_rate

ALPHA, OH = 10.0, 1.0
Q = np.linspace(0.005, 0.95, 200)


class FDGrid:
    """Second-order finite differences on the uniform parity grid x_j = 1 - j h (2n points on
    [-1, 1], none on the axis), folded like :class:`capelastic.numerics.chebyshev.RadialGrid`."""

    def __init__(self, n):
        self.n = n
        M = 2 * n
        h = 2.0 / (M - 1)
        x = 1.0 - h * np.arange(M)
        D = np.zeros((M, M))
        for i in range(1, M - 1):
            D[i, i - 1], D[i, i + 1] = 1 / (2 * h), -1 / (2 * h)  # x decreases with j
        D[0, :3] = np.array([3, -4, 1]) / (2 * h)
        D[-1, -3:] = np.array([-1, 4, -3]) / (2 * h)
        flip = slice(M - 1, n - 1, -1)
        self.r = x[:n]
        self.De = D[:n, :n] + D[:n, flip]
        self.Do = D[:n, :n] - D[:n, flip]
        self.Te = np.eye(n)
        self.Te[:, 0] = 1.0
        self.DeT = self.De.copy()
        self.DeT[:, 0] = 0.0


class FDModel(AxisymmetricModel):
    def grid(self, n):
        return FDGrid(n)


def rel_err(w, ref):
    """(max pointwise relative error, same away from the zero crossing |omega| < 0.05 max|omega|)."""
    e = np.abs(w - ref) / np.abs(ref)
    away = np.abs(ref) > 0.05 * np.max(np.abs(ref))
    return float(np.max(e)), float(np.max(e[away]))


def baseline_fd(m, qs, n):
    out = []
    for q in qs:
        A, B = m.operators(q, OH, n)
        w = sl.eig(A, B, right=False)
        w = w[np.isfinite(w) & (np.abs(w) < 1e6)]
        g = slender_growth_rate(q, ALPHA, OH)[()]
        out.append(w[np.argmin(np.abs(w - g))])
    return np.array(out)


def baseline_mpmath(qs):
    import mpmath as mp

    mp.mp.dps = 30

    def f(w, q):
        K = OH * w + 1 / mp.mpf(ALPHA)
        nu = K / w
        l = mp.sqrt(q * q + w / nu)
        I0, I1 = (lambda x: mp.besseli(0, x)), (lambda x: mp.besseli(1, x))
        I1p = lambda x: I0(x) - I1(x) / x  # noqa: E731
        return (w * w + 2 * nu * w * q * q * (I1p(q) / I0(q) - 2 * q * l / (q * q + l * l) * I1(q) / I0(q) * I1p(l) / I1(l))
                - q * I1(q) / I0(q) * (1 - q * q) * (l * l - q * q) / (l * l + q * q))

    out = []
    for q in qs:
        g = slender_growth_rate(q, ALPHA, OH)[()]
        out.append(complex(mp.findroot(lambda w: f(w, mp.mpf(q)), mp.mpf(g.real))))
    return np.array(out)


def main(png=None):
    try:
        from threadpoolctl import threadpool_info

        blas = {d["internal_api"]: d["num_threads"] for d in threadpool_info()}
    except ImportError:
        blas = "threadpoolctl missing"
    print(f"# alpha = {ALPHA}, Oh = {OH}, {Q.size} wavenumbers in [{Q[0]}, {Q[-1]}]; BLAS threads {blas}")

    # --- closed form (reference)
    t = time.perf_counter()
    w_ref = exact_growth_rate(Q, ALPHA, OH, return_complex=True)
    t_exact = time.perf_counter() - t
    t = time.perf_counter()
    exact_growth_rate(Q, ALPHA, OH, return_complex=True)
    t_exact2 = time.perf_counter() - t

    # --- collocation, cold then warm
    t = time.perf_counter()
    m = AxisymmetricModel(ce.NeoHookean(), ALPHA)
    w_col = m.growth_rate(Q, OH, return_complex=True)
    t_cold = time.perf_counter() - t
    ev = [e for e in codegen.EVENTS if e["kind"] == "axisym-tangent"][-1]
    t = time.perf_counter()
    m2 = AxisymmetricModel(ce.NeoHookean(), ALPHA)
    m2.growth_rate(Q, OH, return_complex=True)
    t_newmodel = time.perf_counter() - t
    times = []
    for _ in range(3):
        t = time.perf_counter()
        m.growth_rate(Q, OH, return_complex=True)
        times.append(time.perf_counter() - t)
    t_warm = min(times)
    err_col = rel_err(w_col, w_ref)
    n_def = default_n(m, Q, OH)

    # --- baseline 2: mpmath on the textbook relation
    idx = np.linspace(0, Q.size - 1, 20).astype(int)
    t = time.perf_counter()
    w_mp = baseline_mpmath(Q[idx])
    t_mp = (time.perf_counter() - t) * Q.size / idx.size
    err_mp_vs_ref = rel_err(w_mp, w_ref[idx])

    print("\n## 200-point curve")
    print("max relative error against the closed form: at every q / away from the zero crossing at q_m")
    print(f"{'method':58s} {'time [s]':>10s} {'rel. error':>19s}")
    E = lambda e: f"{e[0]:9.1e} /{e[1]:8.1e}"  # noqa: E731
    print(f"{'closed form exact_growth_rate (first call / again)':58s} {t_exact:6.3f}/{t_exact2:5.3f} {'(reference)':>19s}")
    print(f"{'mpmath.findroot, textbook relation, 30 digits (x10 of 20)':58s} {t_mp:10.2f} {E(err_mp_vs_ref)}")
    print(f"{f'collocation n = {n_def}, cold (sympy+kernel compile+pencil)':58s} {t_cold:10.3f} {E(err_col)}")
    print(f"{'  of which kernel module generate + compile':58s} {ev['generate_s'] + ev['load_s']:10.3f}")
    print(f"{'collocation, new model, kernel cached':58s} {t_newmodel:10.3f} {E(err_col)}")
    print(f"{'collocation, warm (pencil reused)':58s} {t_warm:10.3f} {E(err_col)}")

    fdm = FDModel(ce.NeoHookean(), ALPHA)
    sub = np.linspace(0, Q.size - 1, 10).astype(int)
    for nfd in (25, 50, 100):
        t = time.perf_counter()
        w_fd = baseline_fd(fdm, Q[sub], nfd)
        t_fd = (time.perf_counter() - t) * Q.size / sub.size
        e_fd = rel_err(w_fd, w_ref[sub])
        print(f"{f'baseline FD (2nd order), n = {nfd}, dense eig (x20 of 10)':58s} {t_fd:10.2f} {E(e_fd)}")

    # --- convergence in n
    print("\n## error against Chebyshev points n (max over the 200 q; and alpha = 1e4, Oh = 0, q = 0.6)")
    ns = np.arange(4, 31, 2)
    soft = AxisymmetricModel(ce.NeoHookean(), 1e4)
    w_soft = exact_growth_rate(0.6, 1e4, 0.0)
    errs, errs_soft = [], []
    print(f"{'n':>4s} {'alpha=10,Oh=1':>14s} {'alpha=1e4,Oh=0':>15s} {'time [s]':>9s}")
    for n in ns:
        t = time.perf_counter()
        w = m.growth_rate(Q, OH, n=int(n), return_complex=True)
        dt = time.perf_counter() - t
        e = max(np.max(np.abs(w - w_ref) / np.abs(w_ref)), 1e-17)
        es = max(abs(soft.growth_rate(0.6, 0.0, n=int(n)) - w_soft) / w_soft, 1e-17)
        errs.append(e)
        errs_soft.append(es)
        print(f"{n:4d} {e:14.2e} {es:15.2e} {dt:9.3f}")
    if png:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(5, 3.6))
        ax.semilogy(ns, errs, "o-", label=r"$\alpha=10$, Oh$=1$ (200 q)")
        ax.semilogy(ns, errs_soft, "s-", label=r"$\alpha=10^4$, Oh$=0$, $q=0.6$")
        ax.axhline(1e-10, color="k", lw=0.5, ls="--")
        ax.set_xlabel("Chebyshev points n (radius)")
        ax.set_ylabel("max relative error vs closed form")
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(png, dpi=120)
        print(f"\nwrote {png}")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("png", nargs="?", metavar="out.png",
                    help="also plot the error against the number of Chebyshev points n to this file")
    a = ap.parse_args()
    main(a.png)
