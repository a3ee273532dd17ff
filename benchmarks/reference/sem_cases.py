"""Case set-up for the spectral-element reference solver (sem.py): the cases of
tests/reference/axisymmetric_equilibria.json, the slender initial guess, the graded meshes of the
two families, and the initial state in slender kinematics.

Copied (trimmed) from the code that made the reference values.  The only change of substance: the
slender profile comes from capelastic's public API, ``SlenderModel(material, alpha).periodic_state(L)``
(string at z = 0 and bead at z = L/2 there; moved here to bead at z = 0), instead of stored files.
The slender state only grades the mesh and starts Newton; nothing of capelastic enters the discrete
equations or the post-processing.

Run as a script to solve one case on one family from the slender guess and compare with the JSON:

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/reference/sem_cases.py nh_a50 B 10 12
"""
import json
import os
import sys
import time

import numpy as np
from scipy.interpolate import CubicSpline

from sem import SEM, make_material

CASES = {
    "nh_a10": dict(material="nh", alpha=10.0, L=24.8218440089),
    "nh_a20": dict(material="nh", alpha=20.0, L=18.7635503798),
    "nh_a50": dict(material="nh", alpha=50.0, L=16.7348838169),
    "nh_a100": dict(material="nh", alpha=100.0, L=16.1919856720),
    "nh_a10.08_long": dict(material="nh", alpha=10.08, L=197.403209394),
    "gent10_a50": dict(material="gent", Jm=10.0, alpha=50.0, L=16.7348838169),
}

GEO5 = (0.0, 0.5, 0.8, 0.92, 0.97, 1.0)
GEO7 = (0.0, 0.5, 0.8, 0.92, 0.97, 0.99, 0.997, 1.0)


def family(name, fam):
    """Mesh of family "B" (2 radial elements, Z graded by slender arclength) or "A" (radial grading
    toward the free surface, finer Z), as used for the reference values: dict(Rb, nZ, var)."""
    long = name == "nh_a10.08_long"
    var = (0.05, 0.25) if long else None
    if fam == "B":
        return dict(Rb=(0.0, 0.6, 1.0), nZ=20 if long else 16, var=var)
    if fam == "A":
        Rb = GEO7 if name in ("nh_a50", "nh_a100") else GEO5
        return dict(Rb=Rb, nZ=28 if long else 24, var=var)
    raise ValueError(fam)


def capelastic_material(c):
    import capelastic as ce

    return ce.NeoHookean() if c["material"] == "nh" else ce.Gent(Jm=c["Jm"])


class Guess:
    """Slender profile h(z) (z from bead centre), its Lagrangian map Z(z) = int h^2 dz, arclength s(z)."""

    def __init__(self, name, nz=40001):
        import capelastic as ce

        c = CASES[name]
        st = ce.SlenderModel(capelastic_material(c), alpha=c["alpha"]).periodic_state(c["L"])
        self.state = st
        self.L = float(st.wavelength)
        self.Lh = self.L / 2
        z = np.linspace(0.0, self.Lh, nz)
        prof = st.profile  # string at z = 0, bead at z = L/2: move the bead to z = 0
        h = prof.h(self.Lh - z)
        hp = -prof.slope(self.Lh - z)
        self.hs = CubicSpline(z, h)
        self.z = z
        self.h = h
        self.hp = hp
        # cumulative integrals (Simpson-like accuracy with spline antiderivative)
        h2 = CubicSpline(z, h ** 2).antiderivative()
        Z = h2(z) - h2(z[0])
        Z *= self.Lh / Z[-1]  # volume of the slender state is the cylinder's to 1e-15; remove rounding
        self.Zofz = Z
        ds = np.sqrt(1 + hp ** 2)
        s = CubicSpline(z, ds).antiderivative()(z)
        self.s = s - s[0]
        hpp = np.gradient(hp, z)
        self.kappa = 1 / (h * np.sqrt(1 + hp ** 2)) - hpp / (1 + hp ** 2) ** 1.5

    def z_of_Z(self, Z):
        return np.interp(Z, self.Zofz, self.z)

    def h_of_Z(self, Z):
        return np.interp(Z, self.Zofz, self.h)

    def kappa_of_Z(self, Z):
        return np.interp(Z, self.Zofz, self.kappa)

    def zbreaks(self, nZ, beta=0.0, gamma=0.0, var=None):
        """Element boundaries in Z equidistributing m = s + beta*Z + gamma*z (s: slender arclength), or,
        with var=(eps, expo), m = int [eps + (|h'|/max|h'|)^expo] dz (long periods: elements grow
        geometrically into the exponentially flat plateaus)."""
        if var is None:
            m = self.s + beta * self.Zofz + gamma * self.z
        else:
            eps, expo = var
            w = eps + (np.abs(self.hp) / np.abs(self.hp).max()) ** expo
            m = CubicSpline(self.z, w).antiderivative()(self.z)
            m = m - m[0]
        targets = np.linspace(0, m[-1], nZ + 1)
        Zb = np.interp(targets, m, self.Zofz)
        Zb[0], Zb[-1] = 0.0, self.Lh
        return Zb


def build(name, N, nZ, Rb=(0.0, 0.6, 1.0), beta=0.0, gamma=0.0, nq_extra=3, var=None, guess=None, mat=None):
    """The SEM discretisation of case `name` with degree N on the graded mesh (nZ elements in Z)."""
    c = CASES[name]
    g = Guess(name) if guess is None else guess
    assert abs(g.L - c["L"]) < 1e-8, (g.L, c["L"])
    if mat is None:
        mat = make_material(c["material"], Jm=c.get("Jm"))
    Zb = g.zbreaks(nZ, beta, gamma, var)
    S = SEM(np.asarray(Rb, float), Zb, N, c["alpha"], mat, nq_extra=nq_extra)
    return S, g


def slender_initial(S, g):
    """r = R h(z), z(Z) of the slender map dZ = h^2 dz, p = h^2 + alpha kappa (slender kinematics)."""
    alpha = S.alpha

    def pf(R, Z):
        h = g.h_of_Z(Z)
        return h ** 2 + alpha * g.kappa_of_Z(Z) + 0 * R

    return S.from_functions(lambda R, Z: R * g.h_of_Z(Z), lambda R, Z: g.z_of_Z(Z) + 0 * R, pf)


def solve(name, N, fam="B", guess=None, mat=None, dtau=None):
    """One solve from the slender guess: pseudo-transient continuation (dtau = 0.1, 1.0 for the long
    case, as for the reference values), then Newton to the round-off floor.  Returns (quantities, info)."""
    f = family(name, fam)
    S, g = build(name, N, f["nZ"], Rb=f["Rb"], var=f["var"], guess=guess, mat=mat)
    if dtau is None:
        dtau = 1.0 if name == "nh_a10.08_long" else 0.1
    U, hist = S.newton(slender_initial(S, g), tol=1e-13, dtau=dtau, maxit=40)
    return S.quantities(U), dict(ndof=S.ndof, iterations=len(hist), residual=hist[-1])


def reference(name, path=None):
    path = path or os.path.join(os.path.dirname(__file__), "..", "..", "tests", "reference",
                                "axisymmetric_equilibria.json")
    with open(path) as fh:
        return {c["case"]: c for c in json.load(fh)["cases"]}[name]


if __name__ == "__main__":
    name, fam = sys.argv[1], sys.argv[2]
    Ns = [int(a) for a in sys.argv[3:]] or [10]
    ref = reference(name)
    g = Guess(name)
    mat = make_material(CASES[name]["material"], Jm=CASES[name].get("Jm"))
    print(f"{name}, family {fam}: error = max |q - q_ref| over r_min, r_max, Tbar, Kbar")
    for N in Ns:
        t = time.perf_counter()
        q, info = solve(name, N, fam, guess=g, mat=mat)
        dt = time.perf_counter() - t
        err = max(abs(q[k] - ref[k]) for k in ("r_min", "r_max", "Tbar", "Kbar"))
        print(f"N={N:2d} ndof={info['ndof']:6d} its={info['iterations']:3d} |G|={info['residual']:.1e} "
              f"t={dt:6.1f}s error={err:.2e} " + " ".join(f"{k}={v:.14f}" for k, v in q.items()), flush=True)
