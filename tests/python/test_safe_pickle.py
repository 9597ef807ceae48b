"""umcvae.safe_pickle: pickles of plain arrays load; anything that names another global is refused
before it runs."""
import os
import pickle

import numpy as np
import pytest

from umcvae.errors import InputError
from umcvae.safe_pickle import load_array_pickle


class Payload:
    def __init__(self, marker):
        self.marker = marker

    def __reduce__(self):
        return os.system, (f"touch {self.marker}",)


@pytest.mark.parametrize("protocol", [0, 2, 4, 5])
def test_arrays_scalars_and_containers_load(tmp_path, protocol):
    data = {"poses": [np.arange(6, dtype=np.float32).reshape(2, 3), np.eye(3)], "y": [np.int64(4), 5],
            "name": "x", "raw": b"\x00\xff", "fortran": np.asfortranarray(np.ones((2, 3)))}
    path = tmp_path / "a.pkl"
    path.write_bytes(pickle.dumps(data, protocol=protocol))
    got = load_array_pickle(path, "arrays")
    assert got["name"] == "x" and got["raw"] == b"\x00\xff" and got["y"] == [4, 5]
    assert all(np.array_equal(a, b) for a, b in zip(got["poses"], data["poses"]))
    assert np.array_equal(got["fortran"], data["fortran"])


def test_a_payload_is_refused_before_it_runs(tmp_path):
    marker = tmp_path / "ran"
    path = tmp_path / "p.pkl"
    path.write_bytes(pickle.dumps({"poses": Payload(marker)}))
    with pytest.raises(InputError, match=r"p\.pkl: refused: it names the Python global posix\.system"):
        load_array_pickle(path, "arrays")
    assert not marker.exists()
    path.write_bytes(pickle.dumps(np.array([Payload(marker)], dtype=object)))
    with pytest.raises(InputError, match="refused: it names the Python global posix.system"):
        load_array_pickle(path, "arrays")
    assert not marker.exists()


def test_a_damaged_pickle_is_one_error(tmp_path):
    path = tmp_path / "d.pkl"
    path.write_bytes(pickle.dumps({"a": np.zeros(100)})[:50])
    with pytest.raises(InputError, match=r"d\.pkl: is damaged or not a pickle \(\w+\), expected ACTOR's"):
        load_array_pickle(path, "ACTOR's humanact12poses.pkl")
