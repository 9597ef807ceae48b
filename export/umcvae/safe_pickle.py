"""Pickles of plain arrays, read without running anything they hold.

ArrayUnpickler rebuilds only numpy arrays, dtypes and numeric scalars (and the latin1 bytes that
protocol 2 writes through _codecs.encode) besides pickle's own containers; any other global is
refused before it is looked up, so a payload (`__reduce__` -> exec, os.system, ...) never runs.
Subclasses admit a few more stand-ins (umcvae.body.smpl_file: SMPL's sparse matrix, chumpy's Ch).
"""
from __future__ import annotations

import pickle

import numpy as np

from umcvae.errors import InputError

class Refused(pickle.UnpicklingError):
    """A global the unpickler does not admit (as opposed to a damaged pickle)."""


_NUMPY_RECONSTRUCT = np.zeros(1).__reduce__()[0]
_NUMPY_CORE = ("numpy.core.multiarray", "numpy._core.multiarray")


def _ndarray_reconstruct(subtype, shape, dtype_code):
    if subtype is not np.ndarray:
        raise Refused(f"refused to rebuild an array of type {subtype!r}")
    return _NUMPY_RECONSTRUCT(np.ndarray, shape, dtype_code)


def _scalar(dtype, data=None):
    if not isinstance(dtype, np.dtype) or dtype.hasobject or not isinstance(data, bytes):
        raise Refused("refused a numpy scalar that is not plain numbers")
    return np.frombuffer(data, dtype)[0]


def _latin1_bytes(text, encoding="latin1"):
    """_codecs.encode as protocol 2 uses it to write bytes: (str, 'latin1') -> bytes, nothing else."""
    if not isinstance(text, str) or encoding not in ("latin1", "latin-1"):
        raise Refused("refused a _codecs.encode call that does not rebuild bytes")
    return text.encode("latin1")


def _frombuffer(buf, dtype, shape, order):
    """numpy's protocol-5 array rebuild, for plain numeric dtypes only."""
    dtype = np.dtype(dtype)
    if dtype.hasobject or order not in ("C", "F"):
        raise Refused("refused a protocol-5 array that is not plain numbers")
    return np.frombuffer(buf, dtype).reshape(shape, order=order).copy()


class ArrayUnpickler(pickle.Unpickler):
    """Admits numpy arrays, dtypes and scalars; refuses every other global."""

    def find_class(self, module, name):
        if module in _NUMPY_CORE and name == "_reconstruct":
            return _ndarray_reconstruct
        if module in _NUMPY_CORE and name == "scalar":
            return _scalar
        if module == "numpy" and name in ("ndarray", "dtype"):
            return getattr(np, name)
        if module == "_codecs" and name == "encode":
            return _latin1_bytes
        if module in ("numpy.core.numeric", "numpy._core.numeric") and name == "_frombuffer":
            return _frombuffer
        raise Refused(f"it names the Python global {module}.{name}, which a pickle of plain "
                                     "arrays does not hold")


def load_array_pickle(path, expected: str, unpickler=ArrayUnpickler):
    """The object in the pickle at `path`; InputError naming the file and `expected` when it is
    damaged or names a global `unpickler` does not admit."""
    try:
        with open(path, "rb") as f:
            return unpickler(f, encoding="latin1").load()
    except Refused as e:
        raise InputError(path, f"refused: {e}") from None
    except (pickle.UnpicklingError, EOFError, ValueError, TypeError, AttributeError, IndexError, KeyError, MemoryError) as e:
        raise InputError(path, f"is damaged or not a pickle ({type(e).__name__}), expected {expected}") from None
