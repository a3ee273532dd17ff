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
    with h5py.File(path, "a") as f:
        f["panels"].attrs["n"] = 40  # series longer than the stored coefficients: out-of-bounds reads
    with pytest.raises(ce.CheckpointError, match="has shape"):
        ce.read_result(path)
