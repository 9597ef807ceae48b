"""Atomic writes (a crash never leaves a half-written artifact or checkpoint) and the one
checkpoint reader (weights only: a checkpoint can never run code when it is loaded)."""
import hashlib
import json
import os
import pickle
import re
import tempfile
import warnings
import zipfile

from umcvae.errors import InputError, first_line


def atomic_write_bytes(path: str, data: bytes) -> None:
    """Write to a temporary file in the same folder, fsync, then rename over `path`."""
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=".tmp-", dir=folder)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, 0o644)  # mkstemp makes 0600; artifacts are meant to be served and shared
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def atomic_write_json(path: str, obj) -> None:
    atomic_write_bytes(path, (json.dumps(obj, indent=1, sort_keys=False) + "\n").encode())


def atomic_torch_save(obj, path: str) -> None:
    import io

    import torch
    buf = io.BytesIO()
    torch.save(obj, buf)
    atomic_write_bytes(path, buf.getvalue())


def sha256_file(path: str) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


class CheckpointError(InputError):
    """A checkpoint that is missing, empty, truncated, of another kind, or refused."""


def checkpoint_globals() -> list:
    """Every global a checkpoint may name besides torch's own (tensors, plain containers, numbers,
    strings): numpy's RNG state as run checkpoints stored it before it became a plain list
    (np.random.get_state(): a uint32 ndarray)."""
    import numpy as np
    try:
        from numpy._core.multiarray import _reconstruct
    except ImportError:  # numpy 1.x
        from numpy.core.multiarray import _reconstruct
    return [_reconstruct, np.ndarray, np.dtype, np.dtypes.UInt32DType]


def load_checkpoint(path, expected: str = "a UM-CVAE checkpoint", keys=("config", "model"),
                    map_location="cpu") -> dict:
    """torch.load(path, weights_only=True) -> the checkpoint dict, or CheckpointError naming the
    file: not there, empty, truncated, not a torch.save file, a pickle that names other globals
    than checkpoint_globals() (refused: it could run code), or a dict without `keys`."""
    import torch
    path = str(path)
    if not os.path.isfile(path):
        raise CheckpointError(path, f"no such file, expected {expected}")
    with open(path, "rb") as f:
        head = f.read(4)
    if not head:
        raise CheckpointError(path, f"the file is empty, expected {expected}")
    if head == b"PK\x03\x04":  # torch.save's zip format
        try:
            with zipfile.ZipFile(path) as z:
                names = z.namelist()
        except (zipfile.BadZipFile, OSError):
            raise CheckpointError(path, f"is truncated or damaged (its zip archive cannot be read), "
                                  f"expected {expected}") from None
        if not any(n.endswith("/data.pkl") for n in names):
            raise CheckpointError(path, f"is a zip archive but not a torch checkpoint (no data.pkl), "
                                  f"expected {expected}")
    elif head[0] != 0x80:  # neither the zip format nor a pickle (torch's legacy format)
        raise CheckpointError(path, f"is not a torch checkpoint: it starts with {head!r}, expected "
                              f"{expected} as torch.save writes it (a zip archive, b'PK\\x03\\x04')")
    try:
        with warnings.catch_warnings(), torch.serialization.safe_globals(checkpoint_globals()):
            warnings.simplefilter("ignore", UserWarning)  # "Detected pickle protocol 4 ..."
            obj = torch.load(path, map_location=map_location, weights_only=True)
    except pickle.UnpicklingError as e:
        named = re.search(r"GLOBAL (\S+)", str(e)) or re.search(r"but got (<[^>]+>)", str(e))
        if named:
            raise CheckpointError(path, f"refused: it names the Python global {named.group(1)}, which "
                                  f"a weights-only load does not rebuild (loading it could run code); "
                                  f"expected {expected} of tensors and plain containers") from None
        detail = str(e).split("WeightsUnpickler error:")[-1]
        raise CheckpointError(path, f"is a pickle that is not a torch checkpoint ({first_line(detail)}), refused "
                              f"(unpickling it could run code); expected {expected}") from None
    except Exception as e:  # EOFError, RuntimeError (damaged archive), KeyError (other pickles), ...
        raise CheckpointError(path, f"cannot be read ({type(e).__name__}: {first_line(e)}): the file is "
                              f"truncated or damaged, expected {expected}") from e
    if not isinstance(obj, dict):
        raise CheckpointError(path, f"holds a {type(obj).__name__}, expected {expected} (a dict with "
                              f"keys {', '.join(keys)})")
    missing = [k for k in keys if k not in obj]
    if missing:
        raise CheckpointError(path, f"is not {expected}: it lacks {', '.join(map(repr, missing))} "
                              f"(its keys: {', '.join(map(str, list(obj)[:8]))})")
    return obj
