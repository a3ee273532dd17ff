"""What every time-stepping driver shares (slender and full axisymmetric): opening the evolution
file (refuse, create or continue it), the progress bar, the snapshot clock, and the bookkeeping of
the driver loop (:class:`RunLog`: rows and snapshots of this call, what is not yet in the file,
the checkpoint cadence, the wall clock)."""

from __future__ import annotations

import contextlib
import math
import os
import sys
import time
import warnings
from pathlib import Path

from ..errors import ConvergenceError
from ..results.checkpoint import EvolutionFile

__all__ = ["open_output", "progress_bar", "next_snapshot_time", "want_progress", "RunLog"]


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


class RunLog:
    """The bookkeeping of a driver loop, the same for every model.

    It holds the diagnostics rows and snapshots of this call (``rows``, ``snaps``) and the part not
    yet written to the evolution file (``pending``, ``snaps_buf``), counts the steps since the last
    checkpoint, moves the progress bar and watches the wall clock.  The model-specific parts -- the
    step itself, what a status means, what a checkpoint holds -- stay in the driver.

    Parameters
    ----------
    ef : EvolutionFile or None
    bar : tqdm bar or None
    checkpoint_every : int
        Accepted steps between checkpoints.
    wall_time : float or None
        Seconds after ``t0_wall`` at which :meth:`out_of_time` says stop.
    t0_wall : float
        ``time.perf_counter()`` at the start of the call.
    """

    def __init__(self, ef, bar, checkpoint_every: int, wall_time, t0_wall: float):
        self.ef, self.bar = ef, bar
        self.checkpoint_every, self.wall_time, self.t0_wall = int(checkpoint_every), wall_time, float(t0_wall)
        self.rows: list = []
        self.pending: list = []
        self.snaps: list = []
        self.snaps_buf: list = []
        self.since_ckpt = 0

    def start(self, row, snap) -> None:
        """The initial state of a new run: its diagnostics row and snapshot (not a step)."""
        self.rows.append(row)
        self.pending.append(row)
        self.snapshot(snap)

    def steps_left(self, left: int) -> int:
        """At most ``left`` steps, and no further than the next checkpoint."""
        return min(int(left), self.checkpoint_every - self.since_ckpt)

    def chunk(self, buf, m: int, t_before: float, t: float, t_end: float) -> None:
        """Record the ``m`` diagnostics rows a chunk of steps wrote into ``buf`` (from t_before to t)."""
        if m:
            self.rows.append(buf[:m].copy())
            self.pending.append(self.rows[-1])
            self.since_ckpt += m
        if self.bar is not None:
            self.bar.update(min(t, t_end if math.isfinite(t_end) else t) - t_before)

    def snapshot(self, snap) -> None:
        self.snaps.append(snap)
        self.snaps_buf.append(snap)

    def flush(self) -> None:
        """Append what is pending to the file (the first half of every checkpoint)."""
        self.ef.append(self.pending, self.snaps_buf)

    def checkpoint_if_due(self, checkpoint) -> None:
        """Call ``checkpoint()`` (which flushes and writes the state) when due; forget what it wrote."""
        if self.since_ckpt >= self.checkpoint_every:
            if self.ef is not None:
                checkpoint()
            self.pending, self.snaps_buf = [], []
            self.since_ckpt = 0

    def out_of_time(self) -> bool:
        return self.wall_time is not None and time.perf_counter() - self.t0_wall > float(self.wall_time)

    def final_snapshot(self, t: float, make) -> None:
        """A snapshot of the final state unless the last one is already at ``t``."""
        if not self.snaps or self.snaps[-1][0] != float(t):
            self.snapshot(make())

    def diagnostics(self, ncols: int):
        """This call's diagnostics rows as one (rows, ncols) array."""
        import numpy as np

        return np.concatenate(self.rows, axis=0) if self.rows else np.zeros((0, ncols))

    @contextlib.contextmanager
    def running(self, finish=None):
        """The loop's context: on any error the file is closed (its last checkpoint stays
        complete) and the error goes on; the progress bar is closed in any case.

        ``finish(reason, failure)``, the driver's epilogue, records a run whose step failed (a
        :class:`~capelastic.ConvergenceError`) as a finished file of status ``"failed"``: the last
        accepted state as the final snapshot and checkpoint, the error's message in ``stats``.
        Such a file reads back (:func:`capelastic.read_result`) as a result that says it failed,
        and resumes from that state; the error still propagates, with the file named in its
        diagnostics (``"output"``).  An error while recording it is a warning, never a mask."""
        try:
            yield self
        except ConvergenceError as exc:
            if self.ef is not None and finish is not None:
                try:
                    finish("failed", str(exc))
                    exc.diagnostics.setdefault("output", self.ef.path)
                    exc.add_note(f"the run up to its last accepted step is recorded in {self.ef.path} (status "
                                 "'failed'; capelastic.read_result reads it)")
                except Exception as rec:  # noqa: BLE001 -- the step's error is the one to report
                    warnings.warn(f"could not record the failed run in its file ({type(rec).__name__}: {rec}); its "
                                  "last checkpoint stays complete", RuntimeWarning, stacklevel=3)
            if self.ef is not None:
                self.ef.close()
            raise
        except BaseException:
            if self.ef is not None:
                self.ef.close()
            raise
        finally:
            if self.bar is not None:
                self.bar.close()
