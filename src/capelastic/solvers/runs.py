"""What every time-stepping driver shares (slender and full axisymmetric): opening the evolution
file (refuse, create or continue it), the progress bar, the snapshot clock."""

from __future__ import annotations

import math
import os
import sys
from pathlib import Path

from ..results.checkpoint import EvolutionFile

__all__ = ["open_output", "progress_bar", "next_snapshot_time", "want_progress"]


def want_progress(progress) -> bool:
    """An explicit bool wins; None: only on a terminal and not under CI."""
    if progress is not None:
        return bool(progress)
    if os.environ.get("CI"):
        return False
    return sys.stderr.isatty()


def progress_bar(progress, t_end: float, desc: str):
    """A tqdm bar over simulated time (None when not wanted)."""
    if not want_progress(progress):
        return None
    from tqdm.auto import tqdm

    return tqdm(total=None if not math.isfinite(t_end) else t_end, unit="t", leave=False, desc=desc)


def open_output(output, *, restart, overwrite, kind, material, params, grids, fields, diagnostics, prior_diag,
                prior_snaps):
    """The run's :class:`~capelastic.results.checkpoint.EvolutionFile`, or None without output.

    ``restart=output`` continues that file (truncated to the checkpoint); any other existing
    ``output`` is refused unless ``overwrite`` (FileExistsError, before anything is computed); a
    new file resumed from another one carries that run's history."""
    if output is None:
        return None
    same = restart is not None and Path(restart).resolve() == Path(output).resolve()
    if not same and Path(output).exists() and not overwrite:
        raise FileExistsError(f"output={str(output)!r} exists: pass overwrite=True to replace it, or "
                              "restart=output to continue that run")
    if same:
        return EvolutionFile.reopen(output, kind, fields, diagnostics, prior_diag.shape[0], len(prior_snaps))
    ef = EvolutionFile.create(output, kind, material=material, params=params, grids=grids, snapshot_fields=fields,
                              diagnostics=diagnostics)
    if restart is not None:
        ef.append([prior_diag], prior_snaps)  # carry the history of the interrupted run
    return ef


def next_snapshot_time(next_snap: float, t: float, snapshot_dt: float) -> float:
    """The first snapshot time after t on the grid next_snap + k dt (closed form: no loop over a
    tiny snapshot_dt)."""
    return next_snap + max(1, math.floor((t - next_snap) / float(snapshot_dt)) + 1) * float(snapshot_dt)
