"""Files that cannot lie and a command line that never prints a traceback: every reader validates
what it reads (checksums, shapes, ranges), and bad input or unwritable outputs give one clear error
(one JSON object with --json)."""

import json

import h5py
import numpy as np
import pytest

import capelastic as ce
from capelastic.cli import main
from capelastic.studies.sweeps import study_coexistence


def test_cli_errors_are_one_json_object(capsys, tmp_path):
    assert main(["coexistence", "--alpha", "3", "--json"]) == 2
    out, err = capsys.readouterr()
    d = json.loads(out)
    assert d["error"] == "NoSolutionError" and "alpha_c" in d["message"] and "Traceback" not in err
    assert main(["profile", "--alpha", "30", "-o", str(tmp_path / "missing" / "x.h5"), "--json"]) == 2
    d = json.loads(capsys.readouterr().out)
    assert d["error"] == "FileNotFoundError" and "does not exist" in d["message"]
    assert main(["coexistence", "--alpha", "-1"]) == 2
    assert "alpha=-1.0 is outside the admissible range" in capsys.readouterr().err


def test_sweep_where_every_point_failed_is_not_a_success(capsys):
    assert main(["sweep", "coexistence", "--alpha", "2", "3", "--json"]) == 1
    d = json.loads(capsys.readouterr().out)
    assert d["n_failed"] == 2
    assert main(["sweep", "coexistence", "--alpha", "3", "20", "--json"]) == 0


def test_edited_sweep_point_is_refused(tmp_path):
    path = tmp_path / "sw.h5"
    ce.sweep(study_coexistence, {"alpha": [10.0, 20.0]}, output=path)
    assert ce.SweepResult.from_hdf5(path).complete
    with h5py.File(path, "a") as f:
        f["points/0000001/h1"][()] = 0.5  # a plausible, wrong value
    with pytest.raises(ce.CheckpointError, match="fails its SHA-256 check"):
        ce.SweepResult.from_hdf5(path)
    with pytest.raises(ce.CheckpointError, match="SHA-256"):  # and a resume does not return it either
        ce.sweep(study_coexistence, {"alpha": [10.0, 20.0]}, output=path)


def test_flipped_byte_in_a_checkpoint_is_refused(tmp_path):
    m = ce.SlenderModel(ce.NeoHookean(), 50.0)
    path = tmp_path / "run.h5"
    m.evolve(Oh=1.0, length=16.0, n=32, mode=1, t_end=3.0, output=path, progress=False)
    with h5py.File(path, "a") as f:
        y = f["checkpoint/y"][()]
        b = bytearray(y.tobytes())
        b[100] ^= 0x10  # one bit of one double
        f["checkpoint/y"][()] = np.frombuffer(bytes(b), dtype=y.dtype)
    with pytest.raises(ce.CheckpointError, match="SHA-256"):
        m.evolve(Oh=1.0, length=16.0, n=32, mode=1, t_end=5.0, restart=path, output=None, progress=False)


def test_crafted_profile_file_is_refused(tmp_path):
    prof = ce.SlenderModel(ce.NeoHookean(), 30.0).coexistence_profile()
    path = tmp_path / "p.h5"
    prof.to_hdf5(path)
    assert np.array_equal(ce.read_result(path).h(np.array([0.0, 1.0])), prof.h(np.array([0.0, 1.0])))
    _edit_panels(path, _set_attr("n", 40))  # series longer than the stored coefficients: out-of-bounds reads
    with pytest.raises(ce.CheckpointError, match="SHA-256 digest"):
        ce.read_result(path)
    prof.to_hdf5(path, overwrite=True)
    _edit_panels(path, _set_attr("n", 40), redigest=True)  # crafted: the digest recomputed
    with pytest.raises(ce.CheckpointError, match="has shape"):
        ce.read_result(path)


def _edit_panels(path, fn, redigest=False):
    from capelastic.results._hdf5 import DIGEST_ATTR, content_digest, seal

    with h5py.File(path, "r+") as f:
        fn(f["panels"])
        if redigest:  # a crafted file: the attacker recomputes the digest
            f.attrs[DIGEST_ATTR] = content_digest(f)
    if redigest:
        seal(path)  # ... and the seal of the file's bytes


def _replace(name, fn):
    def edit(g):
        a = fn(np.array(g[name]))
        del g[name]
        g.create_dataset(name, data=a)
    return edit


def _set_attr(name, value):
    def edit(g):
        g.attrs[name] = value
    return edit


EDITS = {
    "panel kind swapped": _replace("kinds", lambda a: np.where(a == a[0], (a[0] + 1) % 5, a).astype(a.dtype)),
    "panel shifted in z": _replace("zlo", lambda a: a + 0.3),
    "end of the window edited": _set_attr("z_hi", -1.0),
    "ends of the stretch map swapped": _replace("tt", lambda a: a[:, ::-1].copy()),
    "series of z(h) scaled": _replace("cz", lambda a: a * 1.001),
}


@pytest.mark.parametrize("edit", sorted(EDITS))
def test_edited_profile_values_are_refused(tmp_path, edit):
    """Value edits that keep every shape valid (the audit of issue 8: a swapped panel kind read
    h = 0, a shifted panel or an edited window end a wrong h(z) by up to 1.5): refused by the content
    digest, and -- for a crafted file whose digest was recomputed -- by the physics: the panels must
    reproduce the file's own samples h(z) and a constant T, pbar."""
    prof = ce.SlenderModel(ce.NeoHookean(), 20.0).coexistence_profile()
    cases = ((False, True, "does not match its SHA-256 digest \\(the seal"),  # the seal refuses it unread
             (False, False, "content does not match its SHA-256 digest"),  # unsealed: the in-file digest does
             (True, True, "edited|inconsistent|not an equilibrium|fail to evaluate"))
    for redigest, sealed, match in cases:
        path = tmp_path / f"p{int(redigest)}{int(sealed)}.h5"
        prof.to_hdf5(path)
        _edit_panels(path, EDITS[edit], redigest)
        if not sealed:
            _unseal(path)
        with pytest.raises(ce.CheckpointError, match=match):
            ce.read_result(path)


def _unseal(path):
    """Zero the seal: the file reads like one written before the seal existed."""
    from capelastic.results._hdf5 import USERBLOCK

    raw = bytearray(path.read_bytes())
    raw[:USERBLOCK] = bytes(USERBLOCK)
    path.write_bytes(bytes(raw))


def test_every_result_file_carries_a_verified_digest(tmp_path):
    from capelastic.results._hdf5 import seal

    m = ce.SlenderModel(ce.NeoHookean(), 20.0)
    for i, r in enumerate((m.coexistence(), m.selected_state(1.0))):
        path = tmp_path / f"r{i}.h5"
        r.to_hdf5(path)
        assert type(ce.read_result(path)) is type(r)
        with h5py.File(path, "r+") as f:
            f.attrs["alpha"] = 20.5  # a plausible edit of a root attribute
        with pytest.raises(ce.CheckpointError, match="the seal"):
            ce.read_result(path)
        _unseal(path)  # without the seal, the in-file digest refuses it
        with pytest.raises(ce.CheckpointError, match="content does not match its SHA-256 digest"):
            ce.read_result(path)
        with h5py.File(path, "r+") as f:
            del f.attrs["content_sha256"]
        seal(path)  # the seal recomputed too: the in-file digest is still required
        with pytest.raises(ce.CheckpointError, match="no content digest"):
            type(r).from_hdf5(path)


def test_results_never_overwrite_silently(tmp_path, capsys):
    co = ce.SlenderModel(ce.NeoHookean(), 10.0).coexistence()
    path = tmp_path / "co.h5"
    co.to_hdf5(path)
    with pytest.raises(FileExistsError, match="overwrite=True"):
        co.to_hdf5(path)
    co.to_hdf5(path, overwrite=True)
    before = path.read_bytes()
    assert main(["coexistence", "--alpha", "12", "-o", str(path), "--json"]) == 2
    d = json.loads(capsys.readouterr().out)
    assert d["error"] == "FileExistsError" and "--overwrite" in d["message"]
    assert path.read_bytes() == before  # untouched, and refused before computing
    assert main(["coexistence", "--alpha", "12", "-o", str(path), "--overwrite", "--json"]) == 0
    capsys.readouterr()
    assert ce.read_result(path).alpha == 12.0


def test_every_writer_seals_its_file(tmp_path):
    """Result files, evolution files (while written and after to_hdf5) and sweep files all end
    with a seal that matches their bytes (the check that runs before h5py parses a file)."""
    from capelastic.results._hdf5 import seal_state

    m = ce.SlenderModel(ce.NeoHookean(), 50.0)
    paths = [m.coexistence().to_hdf5(tmp_path / "co.h5")]
    run = m.evolve(Oh=1.0, length=16.0, n=32, mode=1, t_end=1.0, output=tmp_path / "run.h5", progress=False)
    paths += [tmp_path / "run.h5", run.to_hdf5(tmp_path / "run2.h5") or tmp_path / "run2.h5"]
    ce.sweep(study_coexistence, {"alpha": [10.0]}, output=tmp_path / "sw.h5", progress=False)
    paths.append(tmp_path / "sw.h5")
    for p in paths:
        assert seal_state(p) == "sealed", p
        ce.read_result(p) if p.name != "sw.h5" else ce.SweepResult.from_hdf5(p)


def test_only_files_not_proved_intact_by_their_seal_are_probed(tmp_path, monkeypatch):
    """A sealed file is read without a probe process; a growing file whose seal went stale (a run
    killed between a write and its seal) and a file whose user block is damaged are probed and
    then read as usual; a written-once file that does not match its seal is refused unread."""
    import subprocess

    from capelastic.results import _hdf5

    calls = []
    real = subprocess.run

    def counting(*a, **k):
        calls.append(a[0])
        return real(*a, **k)

    monkeypatch.setattr(_hdf5.subprocess, "run", counting)
    path = tmp_path / "sw.h5"
    ce.sweep(study_coexistence, {"alpha": [10.0, 20.0]}, output=path, progress=False)
    ref = ce.SweepResult.from_hdf5(path)
    assert calls == []
    with h5py.File(path, "a") as f:
        f.attrs["note"] = "touched after the seal"
    assert _hdf5.seal_state(path) == "stale"
    again = ce.SweepResult.from_hdf5(path)
    assert len(calls) == 1 and again.results == ref.results

    co = tmp_path / "co.h5"
    obj = ce.SlenderModel(ce.NeoHookean(), 20.0).coexistence()
    obj.to_hdf5(co)
    raw = bytearray(co.read_bytes())
    raw[3] ^= 0x01  # the seal's magic: the block is no seal any more, the HDF5 body is intact
    co.write_bytes(bytes(raw))
    assert _hdf5.seal_state(co) == "damaged"
    assert ce.read_result(co).h1 == obj.h1 and len(calls) == 2
    obj.to_hdf5(co, overwrite=True)
    raw = bytearray(co.read_bytes())
    raw[-1] ^= 0x01  # the last byte of the body
    co.write_bytes(bytes(raw))
    assert _hdf5.seal_state(co) == "broken"
    with pytest.raises(ce.CheckpointError, match="SHA-256 digest"):
        ce.read_result(co)
    assert len(calls) == 2


@pytest.mark.parametrize("exe", ["missing", None, ""])
def test_a_probe_that_cannot_start_warns_and_reads(tmp_path, monkeypatch, exe):
    """Without an interpreter to start (embedded Python: sys.executable None, empty or gone), an
    unsealed file is read in-process as before the seal, with a RuntimeWarning that says so --
    not a raw OSError or TypeError."""
    from capelastic.results import _hdf5

    co = tmp_path / "co.h5"
    obj = ce.SlenderModel(ce.NeoHookean(), 20.0).coexistence()
    obj.to_hdf5(co)
    _unseal(co)
    monkeypatch.setattr(_hdf5.sys, "executable", str(tmp_path / "no-such-python") if exe == "missing" else exe)
    with pytest.warns(RuntimeWarning, match="cannot be probed"):
        assert ce.read_result(co).h1 == obj.h1


def test_the_probe_imports_nothing_from_the_working_directory(tmp_path, monkeypatch):
    """The probe runs `python -P`: an h5py.py in the working directory is not what it imports."""
    co = tmp_path / "co.h5"
    obj = ce.SlenderModel(ce.NeoHookean(), 20.0).coexistence()
    obj.to_hdf5(co)
    _unseal(co)
    marker = tmp_path / "imported"
    (tmp_path / "h5py.py").write_text(f"open({str(marker)!r}, 'w').close()\n")
    monkeypatch.chdir(tmp_path)
    assert ce.read_result(co).h1 == obj.h1
    assert not marker.exists()


def test_a_probe_ending_in_an_unknown_status_is_a_crash(tmp_path, monkeypatch):
    """Only the probe's own exit codes count as survived: a Windows access violation is a positive
    status (0xC0000005), not a signal."""
    import subprocess

    from capelastic.results import _hdf5

    co = tmp_path / "co.h5"
    ce.SlenderModel(ce.NeoHookean(), 20.0).coexistence().to_hdf5(co)
    _unseal(co)
    monkeypatch.setattr(_hdf5.subprocess, "run",
                        lambda args, **kw: subprocess.CompletedProcess(args, 0xC0000005, b"", b""))
    with pytest.raises(ce.CheckpointError, match="crashes the HDF5 library"):
        ce.read_result(co)


def test_appending_to_a_final_file_leaves_it_resumable(tmp_path):
    """A sweep saved with to_hdf5 (a final seal) and then resumed is marked as growing before it is
    opened for appending: a process killed while appending leaves a stale seal (probed, then read)
    instead of a broken one (refused forever)."""
    from capelastic.results._hdf5 import open_result, seal_state

    path = tmp_path / "sw.h5"
    ce.sweep(study_coexistence, {"alpha": [10.0, 20.0]}, output=tmp_path / "live.h5", progress=False)
    ce.SweepResult.from_hdf5(tmp_path / "live.h5").to_hdf5(path)
    assert seal_state(path) == "sealed"
    f = open_result(path, "sweep", mode="a")
    f.attrs["appended"] = 1  # ... and the process dies before its seal
    f.close()
    assert seal_state(path) == "stale"
    assert ce.SweepResult.from_hdf5(path).complete
    assert ce.sweep(study_coexistence, {"alpha": [10.0, 20.0]}, output=path, progress=False).complete
    assert seal_state(path) == "sealed"
