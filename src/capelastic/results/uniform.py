"""Results about uniform cylinders: the coexisting (COAS) pair and the critical point."""

from __future__ import annotations

import attrs

from ._hdf5 import open_result, read_material, write_header


def _hdf5_scalars(obj, path, kind, names, extra=None):
    import h5py

    with h5py.File(path, "w") as f:
        params = {n: float(getattr(obj, n)) for n in names}
        params.update(extra or {})
        write_header(f, kind, material=obj.material, params=params)


@attrs.frozen
class CoexistenceResult:
    r"""Coexisting uniform cylinders h1 < h2 (``eq_P``, ``eq_T``).

    Attributes
    ----------
    h1, h2 : float
        Thread and cylinder radii (units h0).
    pbar : float
        Common pressure, paper's convention :math:`\bar p = p h_0/\gamma + 3/(2\alpha)` (``nd_P``).
    Tbar : float
        Common tension :math:`T/(\pi\gamma h_0)` (``nd_T``).
    alpha : float
    material : Material
    spinodal : tuple
        (h_s1, h_s2), the radii where alpha_s(h) = alpha.
    """

    h1: float
    h2: float
    pbar: float
    Tbar: float
    alpha: float
    material: object
    spinodal: tuple = (float("nan"), float("nan"))

    def to_dict(self) -> dict:
        return {"alpha": self.alpha, "h1": self.h1, "h2": self.h2, "pbar": self.pbar, "Tbar": self.Tbar,
                "spinodal": list(self.spinodal), "material": self.material.to_dict()}

    def to_hdf5(self, path):
        _hdf5_scalars(self, path, "coexistence", ["h1", "h2", "pbar", "Tbar", "alpha"],
                      {"h_s1": self.spinodal[0], "h_s2": self.spinodal[1]})

    @classmethod
    def from_hdf5(cls, path):
        with open_result(path, "coexistence") as f:
            a = f.attrs
            return cls(h1=float(a["h1"]), h2=float(a["h2"]), pbar=float(a["pbar"]), Tbar=float(a["Tbar"]),
                       alpha=float(a["alpha"]), material=read_material(f), spinodal=(float(a["h_s1"]), float(a["h_s2"])))


@attrs.frozen
class CriticalPoint:
    r"""Critical point of coexistence: :math:`\alpha_c = \min_h\alpha_s(h)` at radius :math:`h_c`."""

    alpha_c: float
    h_c: float
    pbar: float
    Tbar: float
    material: object

    def to_dict(self) -> dict:
        return {"alpha_c": self.alpha_c, "h_c": self.h_c, "pbar": self.pbar, "Tbar": self.Tbar,
                "material": self.material.to_dict()}

    def to_hdf5(self, path):
        _hdf5_scalars(self, path, "critical-point", ["alpha_c", "h_c", "pbar", "Tbar"])

    @classmethod
    def from_hdf5(cls, path):
        with open_result(path, "critical-point") as f:
            a = f.attrs
            return cls(alpha_c=float(a["alpha_c"]), h_c=float(a["h_c"]), pbar=float(a["pbar"]), Tbar=float(a["Tbar"]),
                       material=read_material(f))
