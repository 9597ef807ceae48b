"""SMPL files are read without running anything they hold, and any other file is refused with
one InputError naming the file and the key (umcvae.body.smpl_file)."""
import pickle
import sys
import types
import zipfile

import numpy as np
import pytest
import scipy.sparse

from umcvae.body import smpl_file
from umcvae.body.from_smpl import REQUIRED_KEYS
from umcvae.body.smpl_file import read_smpl
from umcvae.errors import InputError

from test_from_smpl import synthetic_smpl


class Payload:
    """Unpickling this runs exec(): the reader must refuse it before that happens."""

    def __init__(self, marker):
        self.marker = marker

    def __reduce__(self):
        return exec, (f"open({self.marker!r}, 'w').close()",)


def _chumpy_module():
    """A stand-in for chumpy.ch so that the test can write a pickle naming chumpy.ch.Ch."""
    mod = types.ModuleType("chumpy.ch")

    class Ch:
        def __init__(self, x):
            self.x, self.label = x, "terminal"

    Ch.__module__, Ch.__qualname__ = "chumpy.ch", "Ch"
    mod.Ch = Ch
    return mod


def test_smpl_pkl_with_chumpy_and_sparse_regressor(tmp_path, monkeypatch):
    smpl = synthetic_smpl()
    mod = _chumpy_module()
    monkeypatch.setitem(sys.modules, "chumpy.ch", mod)
    monkeypatch.setitem(sys.modules, "chumpy", types.ModuleType("chumpy"))
    data = {**smpl, "v_template": mod.Ch(smpl["v_template"]), "shapedirs": mod.Ch(smpl["shapedirs"]),
            "J_regressor": scipy.sparse.csc_matrix(smpl["J_regressor"]), "bs_style": "lbs"}
    path = tmp_path / "SMPL.pkl"
    for protocol in (2, 4):
        path.write_bytes(pickle.dumps(data, protocol=protocol))
        got = read_smpl(path, REQUIRED_KEYS)
        for key in REQUIRED_KEYS:
            assert np.array_equal(got[key], smpl[key]), key


def test_npz_sparse_regressor_from_its_arrays(tmp_path):
    smpl = synthetic_smpl()
    sparse = scipy.sparse.csr_matrix(smpl.pop("J_regressor"))
    path = tmp_path / "SMPL.npz"
    np.savez(path, **smpl, J_regressor_data=sparse.data, J_regressor_indices=sparse.indices,
             J_regressor_indptr=sparse.indptr, J_regressor_shape=np.array(sparse.shape), J_regressor_format="csr")
    assert np.array_equal(read_smpl(path, REQUIRED_KEYS)["J_regressor"], sparse.toarray())


def _npz_with(path, key, value, **extra):
    np.savez(path, **{key: value}, **extra)
    return path


@pytest.mark.parametrize("kind", ["npz", "pkl"])
def test_payloads_are_refused_before_they_run(tmp_path, kind):
    marker = tmp_path / "payload-ran"
    path = tmp_path / f"SMPL.{kind}"
    if kind == "npz":
        np.savez(path, J_regressor=np.array([Payload(str(marker))], dtype=object))
        match = "key 'J_regressor' holds pickled Python objects, refused"
    else:
        path.write_bytes(pickle.dumps({"J_regressor": Payload(str(marker))}))
        match = "refused: it names the Python global builtins.exec"
    with pytest.raises(InputError, match=match):
        read_smpl(path, REQUIRED_KEYS)
    assert not marker.exists()


def _npy_header_zip(path, shape):
    header = {"descr": "<f8", "fortran_order": False, "shape": shape}
    with zipfile.ZipFile(path, "w") as z, z.open("v_template.npy", "w") as f:
        np.lib.format.write_array_header_1_0(f, header)
        f.write(b"\0" * 64)
    return path


def test_damaged_files_give_one_line(tmp_path, monkeypatch):
    text = tmp_path / "SMPL.pkl"
    text.write_text("not a model\n")
    with pytest.raises(InputError, match=r"is not an SMPL model file .*: it starts with b'not '"):
        read_smpl(text, REQUIRED_KEYS)
    plain = tmp_path / "plain.pkl"
    plain.write_bytes(pickle.dumps({"v_template": [1, 2, 3]}))
    with pytest.raises(InputError, match="key 'v_template' is a list, expected a numeric array"):
        read_smpl(plain, REQUIRED_KEYS)
    listed = tmp_path / "list.pkl"
    listed.write_bytes(pickle.dumps([1, 2]))
    with pytest.raises(InputError, match="holds a list, expected an SMPL model file"):
        read_smpl(listed, REQUIRED_KEYS)
    huge = _npy_header_zip(tmp_path / "huge.npz", (10**7, 10**7))
    with pytest.raises(InputError, match=r"key 'v_template' claims shape \(10000000, 10000000\)"):
        read_smpl(huge, REQUIRED_KEYS)
    truncated = _npy_header_zip(tmp_path / "short.npz", (100, 3))
    with pytest.raises(InputError, match="key 'v_template' is truncated"):
        read_smpl(truncated, REQUIRED_KEYS)
    sparse_file = tmp_path / "sparse.npz"
    with open(sparse_file, "wb") as f:
        f.write(b"PK")
        f.truncate(20 * 2**30)  # 20 GiB, no blocks on disk
    with pytest.raises(InputError, match="is 20 GiB, larger than any SMPL model file"):
        read_smpl(sparse_file, REQUIRED_KEYS)


def test_zip_bomb_refused_before_inflating(tmp_path, monkeypatch):
    monkeypatch.setattr(smpl_file, "MAX_ARRAY_BYTES", 1 << 20)
    bomb = tmp_path / "bomb.npz"
    np.savez_compressed(bomb, v_template=np.zeros((1 << 19, 1)))  # 4 MiB of zeros, a few kB zipped
    assert bomb.stat().st_size < 100_000
    with pytest.raises(InputError, match="key 'v_template' inflates to 0.00391 GiB"):
        read_smpl(bomb, REQUIRED_KEYS)
