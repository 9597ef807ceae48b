"""The FiLM bank map (umcvae.bank_map): principal axes, fixed signs, the shipped file up to date."""
import json
import os

import numpy as np
import pytest

from umcvae.bank_map import MAP_FILE, main, principal_map, shipped_rows, with_bank_map, write_bank_map
from umcvae.io_utils import sha256_file

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MODELS = os.path.join(ROOT, "public", "models")


def test_points_on_a_plane_keep_their_distances():
    rng = np.random.default_rng(0)
    flat = rng.normal(size=(50, 2)) * [3.0, 1.0]
    basis = np.linalg.qr(rng.normal(size=(6, 2)))[0].T  # two orthonormal directions in 6D
    rows = flat @ basis + 5.0
    coords, share = principal_map(rows)
    d_in = np.linalg.norm(rows[:, None] - rows[None], axis=-1)
    d_map = np.linalg.norm(coords[:, None].astype(np.float64) - coords[None], axis=-1)
    assert np.abs(d_in - d_map).max() < 1e-3
    assert share[0] + share[1] == pytest.approx(1.0, abs=1e-3) and share[0] > share[1]
    assert np.abs(coords.mean(axis=0)).max() < 1e-3  # centred


def test_axis_signs_do_not_depend_on_the_rows_sign():
    rng = np.random.default_rng(1)
    rows = rng.normal(size=(40, 8)) * np.arange(8, 0, -1)
    a, _ = principal_map(rows)
    b, _ = principal_map(rows[::-1])
    np.testing.assert_array_equal(a, b[::-1])
    assert a.dtype == np.dtype("<f4") and a.shape == (40, 2)


def test_refuses_too_few_or_bad_rows():
    with pytest.raises(ValueError, match="finite"):
        principal_map(np.zeros((1, 4)))
    with pytest.raises(ValueError, match="finite"):
        principal_map(np.array([[0.0, np.nan], [1.0, 2.0]]))


def test_with_bank_map_places_the_section_and_its_file():
    m = {"schema": "s", "film_bank": {}, "body": {}, "files": {"a.bin": {"bytes": 1}, MAP_FILE: {"bytes": 9}}}
    out = with_bank_map(m, {"file": MAP_FILE}, {"bytes": 2})
    assert list(out) == ["schema", "film_bank", "bank_map", "body", "files"]
    assert out["files"] == {"a.bin": {"bytes": 1}, MAP_FILE: {"bytes": 2}}


def test_the_shipped_map_is_the_map_of_the_shipped_bank(tmp_path):
    with open(os.path.join(MODELS, "manifest.json")) as f:
        manifest = json.load(f)
    section, info = write_bank_map(str(tmp_path), shipped_rows(MODELS, manifest))
    assert manifest["bank_map"] == section, "stale: run `python -m umcvae.bank_map`"
    assert manifest["files"][MAP_FILE] == info
    assert sha256_file(os.path.join(MODELS, MAP_FILE)) == info["sha256"]


def test_cli_writes_the_map_and_names_it_in_the_manifest(tmp_path):
    rows = np.random.default_rng(2).normal(size=(5, 4)).astype("<f2")
    (tmp_path / "bank.bin").write_bytes(rows.tobytes())
    manifest = {"film_bank": {"file": "bank.bin", "dtype": "float16", "count": 5, "dim": 4}, "files": {}}
    (tmp_path / "manifest.json").write_text(json.dumps(manifest))
    assert main(["--models", str(tmp_path)]) == 0
    written = json.loads((tmp_path / "manifest.json").read_text())
    assert written["bank_map"]["count"] == 5
    coords = np.fromfile(tmp_path / MAP_FILE, dtype="<f4").reshape(5, 2)
    np.testing.assert_array_equal(coords, principal_map(rows.astype(np.float32))[0])
    assert written["files"][MAP_FILE]["bytes"] == 40


def test_cli_names_a_bank_that_disagrees_with_the_manifest(tmp_path, capsys):
    (tmp_path / "bank.bin").write_bytes(b"\0" * 6)
    (tmp_path / "manifest.json").write_text(json.dumps({"film_bank": {"file": "bank.bin", "dtype": "float16", "count": 5, "dim": 4}}))
    assert main(["--models", str(tmp_path)]) == 2
    assert "bank.bin: 3 values, the manifest says 5 x 4" in capsys.readouterr().err
