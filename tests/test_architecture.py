"""The architecture as tests: dependencies point one way (materials -> energies -> models -> solvers
-> results, codegen and numerics beside), no model imports a solver at any level, no cycles between
the folders, results import no solver, solvers never write into a model."""

import ast
import importlib.util
from pathlib import Path

import numpy as np
import pytest

import capelastic as ce

SRC = Path(ce.__file__).parent

#: package -> packages it may import (besides itself); "" is the top-level modules errors/validation.
ALLOWED = {
    "errors": set(), "validation": set(),
    "materials": {"errors"},
    "energies": {"errors", "materials"},
    "codegen": {"errors"},
    "numerics": {"errors", "codegen"},
    "models": {"errors", "validation", "materials", "energies", "codegen", "numerics"},
    "results": {"errors", "materials", "energies", "models", "codegen", "numerics"},
    "solvers": {"errors", "validation", "materials", "energies", "models", "codegen", "numerics", "results"},
    "studies": {"errors", "validation", "materials", "energies", "models", "numerics", "solvers", "results"},
    "cli": {"errors", "validation", "materials", "energies", "models", "codegen", "numerics", "solvers", "results",
            "studies"},
}


def _module_name(path: Path) -> str:
    rel = path.relative_to(SRC.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _imports(path: Path):
    """Every capelastic module imported anywhere in the file (module level or inside functions)."""
    tree = ast.parse(path.read_text())
    mod = _module_name(path)
    pkg = mod if path.name == "__init__.py" else mod.rpartition(".")[0]
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names if a.name.startswith("capelastic")}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = pkg.split(".")
                base = base[: len(base) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if not target.startswith("capelastic"):
                continue
            for a in node.names:
                sub = f"{target}.{a.name}"
                out.add(sub if _is_module(sub) else target)
    return out


def _is_module(name: str) -> bool:
    try:
        return importlib.util.find_spec(name) is not None
    except (ModuleNotFoundError, ValueError):
        return False


def _package(mod: str) -> str:
    parts = mod.split(".")
    return parts[1] if len(parts) > 1 else ""


@pytest.fixture(scope="module")
def graph():
    g = {}
    for path in SRC.rglob("*.py"):
        g[_module_name(path)] = _imports(path)
    return g


def test_no_model_imports_a_solver_at_any_level(graph):
    bad = {m: sorted(t for t in ts if t.startswith("capelastic.solvers"))
           for m, ts in graph.items() if m.startswith("capelastic.models")}
    assert not any(bad.values()), bad
    # nor transitively
    seen, stack = set(), [m for m in graph if m.startswith("capelastic.models")]
    while stack:
        m = stack.pop()
        for t in graph.get(m, ()):
            if t not in seen and t in graph:
                seen.add(t)
                stack.append(t)
    assert not [t for t in seen if t.startswith("capelastic.solvers") or t.startswith("capelastic.studies")]


def test_results_import_no_solver(graph):
    bad = {m: sorted(t for t in ts if t.startswith(("capelastic.solvers", "capelastic.studies")))
           for m, ts in graph.items() if m.startswith("capelastic.results")}
    assert not any(bad.values()), bad


def test_layers_point_one_way(graph):
    problems = []
    for m, ts in graph.items():
        src = _package(m)
        if src not in ALLOWED:  # the top-level package, api (the facade), __main__
            continue
        for t in ts:
            dst = _package(t)
            if dst and dst != src and dst not in ALLOWED[src]:
                problems.append(f"{m} -> {t}")
    assert not problems, problems


def test_no_cycles_between_folders(graph):
    edges = {}
    for m, ts in graph.items():
        a = _package(m)
        if a not in ALLOWED:
            continue
        for t in ts:
            b = _package(t)
            if b in ALLOWED and b != a:
                edges.setdefault(a, set()).add(b)
    state = {}

    def visit(n, path):
        state[n] = 1
        for k in edges.get(n, ()):
            if state.get(k) == 1:
                pytest.fail(f"import cycle between folders: {' -> '.join(path + [k])}")
            if k not in state:
                visit(k, path + [k])
        state[n] = 2

    for n in list(edges):
        if n not in state:
            visit(n, [n])


def test_solvers_never_write_into_a_model_statically():
    """No solver assigns an attribute of a model or touches its __dict__."""
    names = {"model", "m", "mdl"}
    problems = []
    for path in (SRC / "solvers").rglob("*.py"):
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            targets = []
            if isinstance(node, (ast.Assign, ast.AugAssign, ast.AnnAssign)):
                targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            for t in targets:
                if isinstance(t, (ast.Attribute, ast.Subscript)) and isinstance(getattr(t, "value", None), ast.Name) \
                        and t.value.id in names:
                    problems.append(f"{path.name}:{node.lineno}")
            if isinstance(node, ast.Attribute) and node.attr == "__dict__" and isinstance(node.value, ast.Name) \
                    and node.value.id in names:
                problems.append(f"{path.name}:{node.lineno} ({node.value.id}.__dict__)")
            if isinstance(node, ast.Call) and getattr(node.func, "id", None) == "setattr" and node.args \
                    and isinstance(node.args[0], ast.Name) and node.args[0].id in names:
                problems.append(f"{path.name}:{node.lineno} (setattr)")
    assert not problems, problems


def test_solvers_leave_the_model_unchanged():
    """A model's state is the same before and after its solvers ran (caches live in the solvers)."""
    m = ce.SlenderModel(ce.NeoHookean(), 30.0)
    before = dict(vars(m))
    par = m.par.copy()
    m.coexistence()
    m.coexistence_profile()
    m.fastest_mode(1.0)
    m.growth_rate(np.array([0.1, 0.2]), 1.0)
    m.selected_state(1.0)
    after = vars(m)
    # the model's own identities, computed lazily by itself (Model.key, Model.structure_key)
    assert set(after) - set(before) <= {"_key", "_structure_key"}
    assert all(after[k] is before[k] for k in before)
    assert np.array_equal(m.par, par)


def test_full_model_solvers_leave_the_model_unchanged():
    """The same for the full axisymmetric model's stability and equilibrium solvers."""
    m = ce.AxisymmetricModel(ce.NeoHookean(), 20.0)
    before = dict(vars(m))
    par = m.par.copy()
    m.growth_rate(0.3, 1.0)
    m.periodic_state(18.7635503798, n=6, N=32, tol=1e-5)
    after = vars(m)
    # besides the identities, the model's own lazily derived physics (functools.cached_property)
    import functools

    own = {k for c in type(m).__mro__ for k, v in vars(c).items() if isinstance(v, functools.cached_property)}
    assert set(after) - set(before) <= {"_key", "_structure_key"} | own
    assert all(after[k] is before[k] for k in before)
    assert np.array_equal(m.par, par)
