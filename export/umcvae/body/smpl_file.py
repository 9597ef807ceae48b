"""Reads a user's SMPL model file without running anything it holds.

An .npz is read member by member: each array's .npy header is checked first (plain numeric
dtype, no pickled objects, a size a body model can have) and only then is its data read, so a
header that claims 10^7 x 10^7 or a zip member that inflates to gigabytes is refused before any
memory is spent. A sparse J_regressor is rebuilt from its arrays (`J_regressor_data`,
`J_regressor_indices`, `J_regressor_indptr`, `J_regressor_shape`, optional `J_regressor_format`
"csr" or "csc": what scipy.sparse.save_npz writes, under the key's prefix).

SMPL's own .pkl goes through an Unpickler that rebuilds only numpy arrays and dtypes, SMPL's
sparse J_regressor (scipy.sparse csc/csr, taken apart into its arrays; scipy is never imported)
and chumpy's `Ch` (only its plain array value `x`): umcvae.safe_pickle's ArrayUnpickler with
those stand-ins. Any other global in the file is refused
before it is looked up, so a payload never runs.

Every failure is an InputError naming the file and the key.
"""
from __future__ import annotations

import os
import zipfile

import numpy as np

from umcvae.errors import InputError
from umcvae.safe_pickle import ArrayUnpickler, Refused, load_array_pickle

MAX_FILE_BYTES = 1 << 30  # SMPL and SMPL-X model files are 40-300 MB
MAX_ARRAY_BYTES = 1 << 30  # ... so is everything they hold, inflated
KIND = "an SMPL model file (.npz of plain arrays, or SMPL's .pkl)"
SPARSE_PARTS = ("data", "indices", "indptr", "shape")


def _check_dtype(path, key: str, dtype: np.dtype) -> None:
    if key.endswith("_format") and dtype.kind in "US":
        return  # a sparse matrix's format name ("csr", "csc")
    if dtype.hasobject:
        raise InputError(path, f"key '{key}' holds pickled Python objects, refused (loading them could run code); "
                               "expected plain numeric arrays (store a sparse J_regressor as "
                               "J_regressor_data/_indices/_indptr/_shape)")
    if dtype.kind not in "biuf":
        raise InputError(path, f"key '{key}' has dtype {dtype}, expected a numeric array")


def _check_size(path, key: str, shape: tuple, itemsize: int) -> None:
    count = 1
    for n in shape:
        count *= int(n)
    if count * itemsize > MAX_ARRAY_BYTES:
        raise InputError(path, f"key '{key}' claims shape {tuple(shape)} ({count * itemsize / 2**30:.3g} GiB), "
                               f"larger than any SMPL model holds (at most {MAX_ARRAY_BYTES >> 30} GiB), refused")


def _read_npz(path, wanted) -> dict:
    """The members `wanted(key)` accepts; the others (posedirs, ...) are never inflated."""
    arrays = {}
    try:
        with zipfile.ZipFile(path) as z:
            for info in z.infolist():
                key = info.filename[:-4] if info.filename.endswith(".npy") else info.filename
                if not wanted(key):
                    continue
                if info.file_size > MAX_ARRAY_BYTES:
                    raise InputError(path, f"key '{key}' inflates to {info.file_size / 2**30:.3g} GiB, larger than "
                                           f"any SMPL model holds (at most {MAX_ARRAY_BYTES >> 30} GiB), refused")
                with z.open(info) as f:
                    version = np.lib.format.read_magic(f)
                    if version not in ((1, 0), (2, 0)):
                        raise InputError(path, f"key '{key}' is a .npy of version {version}, expected 1.0 or 2.0")
                    read_header = np.lib.format.read_array_header_1_0 if version == (1, 0) else \
                        np.lib.format.read_array_header_2_0
                    shape, fortran, dtype = read_header(f, max_header_size=10000)
                    _check_dtype(path, key, dtype)
                    _check_size(path, key, shape, dtype.itemsize)
                    count = int(np.prod(shape, dtype=np.int64))
                    data = f.read(count * dtype.itemsize)
                    if len(data) != count * dtype.itemsize:
                        raise InputError(path, f"key '{key}' is truncated ({len(data)} of {count * dtype.itemsize} "
                                               "bytes), expected a whole array")
                    arrays[key] = np.frombuffer(data, dtype).reshape(shape, order="F" if fortran else "C")
    except InputError:
        raise
    except (zipfile.BadZipFile, ValueError, EOFError, OSError, zipfile.LargeZipFile) as e:
        raise InputError(path, f"is damaged or not an .npz of arrays ({type(e).__name__}: "
                               f"{str(e).splitlines()[0] if str(e) else ''}), expected {KIND}") from None
    return arrays


class _Sparse:
    """scipy's csc/csr matrix as its pickled state (a dict of arrays), never scipy itself."""

    format = "csc"

    def __setstate__(self, state):
        self.state = state if isinstance(state, dict) else {}


class _Csr(_Sparse):
    format = "csr"


class _Ch:
    """chumpy's Ch as its pickled state; only a plain array value `x` is used."""

    def __setstate__(self, state):
        self.state = state if isinstance(state, dict) else {}


def _object_reconstruct(cls, base, state=None):
    """copyreg._reconstructor (protocols 0 and 1), for the stand-ins only."""
    if cls not in (_Sparse, _Csr, _Ch) or base is not object or state is not None:
        raise Refused(f"refused to rebuild {cls!r}")
    return object.__new__(cls)


_SPARSE_MODULES = ("scipy.sparse.csc", "scipy.sparse._csc", "scipy.sparse.csr", "scipy.sparse._csr")


class _SmplUnpickler(ArrayUnpickler):
    """ArrayUnpickler's numpy types, and SMPL's sparse matrices and chumpy's Ch as stand-ins."""

    def find_class(self, module, name):
        if module in _SPARSE_MODULES and name in ("csc_matrix", "csr_matrix"):
            return _Sparse if name == "csc_matrix" else _Csr
        if module in ("copy_reg", "copyreg") and name == "_reconstructor":
            return _object_reconstruct
        if module == "chumpy.ch" and name == "Ch":
            return _Ch
        return super().find_class(module, name)


def _plain(path, key: str, value):
    """A value of the .pkl's dict -> a numeric ndarray (Ch -> its x, sparse -> dense)."""
    if isinstance(value, _Ch):
        value = value.state.get("x")
        if not isinstance(value, np.ndarray):
            raise InputError(path, f"key '{key}' is a chumpy object without a plain array value, refused; "
                                   "expected a numeric array (convert the file to .npz)")
    if isinstance(value, _Sparse):
        s = value.state
        parts = {"data": s.get("data"), "indices": s.get("indices"), "indptr": s.get("indptr"),
                 "shape": np.asarray(s.get("_shape", s.get("shape", ())))}
        return _dense_from_parts(path, key, parts, value.format)
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        value = np.asarray(value)
    if not isinstance(value, np.ndarray):
        raise InputError(path, f"key '{key}' is a {type(value).__name__}, expected a numeric array")
    _check_dtype(path, key, value.dtype)
    return value


def _read_pkl(path) -> dict:
    data = load_array_pickle(path, KIND, _SmplUnpickler)
    if not isinstance(data, dict):
        raise InputError(path, f"holds a {type(data).__name__}, expected {KIND} (a dict of arrays)")
    return {str(k): v for k, v in data.items()}


def _dense_from_parts(path, key: str, parts: dict, fmt: str) -> np.ndarray:
    try:
        rows, cols = (int(n) for n in np.asarray(parts["shape"]).reshape(-1))
        data = np.asarray(parts["data"], dtype=np.float64).reshape(-1)
        indices = np.asarray(parts["indices"], dtype=np.int64).reshape(-1)
        indptr = np.asarray(parts["indptr"], dtype=np.int64).reshape(-1)
    except (TypeError, ValueError):
        raise InputError(path, f"key '{key}' is a sparse matrix whose data/indices/indptr/shape are not numeric arrays "
                               "of 2 dims") from None
    major, minor = (rows, cols) if fmt == "csr" else (cols, rows)
    _check_size(path, key, (rows, cols), 8)
    if (len(indptr) != major + 1 or len(indices) != len(data) or indptr[0] != 0 or indptr[-1] != len(data)
            or np.any(np.diff(indptr) < 0) or (len(indices) and (indices.min() < 0 or indices.max() >= minor))):
        raise InputError(path, f"key '{key}' is a damaged sparse {fmt} matrix (indptr/indices do not fit its shape "
                               f"{(rows, cols)})")
    dense = np.zeros((major, minor))
    np.add.at(dense, (np.repeat(np.arange(major), np.diff(indptr)), indices), data)
    return dense if fmt == "csr" else dense.T


def read_smpl(path, keys: tuple) -> dict:
    """{key: numeric ndarray} for `keys` of the SMPL file at `path` (.npz or .pkl, told apart by
    their first bytes); a sparse J_regressor comes back dense. InputError for anything else."""
    if not os.path.isfile(path):
        raise InputError(path, f"no such file, expected {KIND}")
    size = os.path.getsize(path)
    if size > MAX_FILE_BYTES:
        raise InputError(path, f"is {size / 2**30:.3g} GiB, larger than any SMPL model file "
                               f"(at most {MAX_FILE_BYTES >> 30} GiB), refused")
    with open(path, "rb") as f:
        head = f.read(4)
    if head.startswith(b"PK"):
        raw = _read_npz(path, lambda key: key in keys or any(key.startswith(f"{k}_") for k in keys))
    elif head[:1] == b"\x80":
        raw = {k: _plain(path, k, v) for k, v in _read_pkl(path).items() if k in keys}
    else:
        raise InputError(path, f"is not {KIND}: it starts with {head!r}" if head else f"the file is empty, expected {KIND}")
    for key in keys:
        prefix = f"{key}_"
        if key not in raw and all(prefix + p in raw for p in SPARSE_PARTS):
            fmt = np.asarray(raw.get(prefix + "format", "csr")).reshape(-1)[0]
            fmt = fmt.decode("latin1") if isinstance(fmt, bytes) else str(fmt)
            if fmt not in ("csr", "csc"):
                raise InputError(path, f"key '{prefix}format' is {fmt!r}, expected 'csr' or 'csc'")
            raw[key] = _dense_from_parts(path, key, {p: raw[prefix + p] for p in SPARSE_PARTS}, fmt)
    missing = [k for k in keys if k not in raw]
    if missing:
        raise InputError(path, f"lacks keys {missing}, expected {KIND} with {list(keys)}")
    return {k: raw[k] for k in keys}
