"""Start-up cost: wall time of CLI commands in a fresh process, with an empty and with a warm kernel
cache, and which kernel modules each run compiled or loaded.

Run:  .venv/bin/python benchmarks/bench_startup.py [--phase-map]

`capelastic coexistence --alpha 102 --json` (goal: <= 2 s warm); with --phase-map also the main job
`capelastic phase-map` end to end: cold (nothing compiled for the law), warm, and for a second law
(Gent) on a kernel cache that is warm for the package's generic numerics but cold for that law
(goals: <= 10 s for a new law, <= 3 s warm for neo-Hookean and Gent).

The generic numerics are compiled once per installation into the package's own numba cache; the
"empty cache" rows empty only the kernel cache of the laws (``CAPELASTIC_CACHE_DIR``).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

EXE = [sys.executable, "-m", "capelastic", "-v"]


def run(args, cache):
    env = dict(os.environ, CAPELASTIC_CACHE_DIR=str(cache))
    t = time.perf_counter()
    p = subprocess.run(EXE + args, capture_output=True, text=True, env=env, cwd=cache)
    dt = time.perf_counter() - t
    if p.returncode:
        raise RuntimeError(p.stderr)
    lines = [ln.split("codegen: ", 1)[1] for ln in p.stderr.splitlines() if "capelastic.codegen" in ln]
    return dt, lines


def report(name, args, repeat_warm=3):
    with tempfile.TemporaryDirectory() as d:
        cache = Path(d)
        cold, lines = run(args, cache)
        print(f"{name}\n  empty cache: {cold:6.2f} s")
        for ln in lines:
            print(f"    {ln}")
        warm = []
        for _ in range(repeat_warm):
            w, lines = run(args, cache)
            warm.append(w)
        print(f"  warm cache:  {min(warm):6.2f} s (min of {repeat_warm})")
        for ln in lines:
            print(f"    {ln}")


def main(phase_map=False):
    report("capelastic coexistence --alpha 102 --json", ["coexistence", "--alpha", "102", "--json"], 5)
    report("capelastic profile --alpha 102 (COAS front)", ["profile", "--alpha", "102", "-o", "front.h5", "--overwrite"])
    if phase_map:
        report("capelastic phase-map", ["phase-map", "-o", "pm.h5", "--plot", "pm.png", "--overwrite"], 2)
        report("capelastic phase-map --material gent --Jm 10",
               ["phase-map", "--material", "gent", "--Jm", "10", "-o", "pm.h5", "--plot", "pm.png", "--overwrite"], 2)


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--phase-map", action="store_true",
                    help="also time `capelastic phase-map` end to end (neo-Hookean cold and warm, Gent)")
    a = ap.parse_args()
    main(phase_map=a.phase_map)
