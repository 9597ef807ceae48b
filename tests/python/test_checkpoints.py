"""Checkpoints load weights only (umcvae.io_utils.load_checkpoint): the committed ones, run
checkpoints old and new, and the refusals (a payload never runs). The commands' messages for
damaged checkpoints are rows of test_hostile_inputs.py."""
import glob
import os
import pickle
import random

import numpy as np
import pytest
import torch

from umcvae.evaluate.recognizer import load_recognizer
from umcvae.io_utils import CheckpointError, checkpoint_globals, load_checkpoint
from umcvae.model import model_from_checkpoint
from umcvae.train_utils.run_state import rng_state, set_rng_state

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
COMMITTED = sorted(glob.glob(os.path.join(ROOT, "export", "checkpoints", "**", "*.pt"), recursive=True))


def test_every_committed_checkpoint_loads_weights_only():
    assert len(COMMITTED) >= 2
    for path in COMMITTED:
        assert torch.serialization.get_unsafe_globals_in_checkpoint(path) == [], path
        if os.path.basename(path).startswith("recognizer"):
            load_recognizer(path)
        else:
            model, ckpt = model_from_checkpoint(path)
            assert not model.training and "steps" in ckpt, path


def _draws():
    return torch.rand(3).tolist(), np.random.rand(3).tolist(), [random.random() for _ in range(3)]


def test_run_checkpoint_rng_state_is_plain_and_restores_the_streams(tmp_path):
    path = str(tmp_path / "checkpoint.pt")
    torch.save({"config": {}, "model": {}, "rng": rng_state()}, path)
    expected = _draws()
    assert torch.serialization.get_unsafe_globals_in_checkpoint(path) == []
    torch.load(path, weights_only=True)  # no allowed globals needed
    set_rng_state(load_checkpoint(path)["rng"])
    assert _draws() == expected


def test_older_run_checkpoint_with_numpy_state_still_loads(tmp_path):
    """Run checkpoints written before the RNG state became plain hold np.random.get_state()
    itself: exactly checkpoint_globals() are needed to read them."""
    path = str(tmp_path / "checkpoint.pt")
    state = {"torch": torch.get_rng_state(), "numpy": np.random.get_state(), "python": random.getstate()}
    torch.save({"config": {}, "model": {}, "rng": state}, path)
    expected = _draws()
    names = torch.serialization.get_unsafe_globals_in_checkpoint(path)
    allowed = {f"{g.__module__}.{g.__qualname__}" for g in checkpoint_globals()}
    assert names and set(names) <= allowed, (names, allowed)
    set_rng_state(load_checkpoint(path)["rng"])
    assert _draws() == expected


class _Payload:
    def __init__(self, marker):
        self.marker = marker

    def __reduce__(self):
        return os.mkdir, (self.marker,)


@pytest.mark.parametrize("how", ["torch.save", "pickle protocol 2", "pickle protocol 4"])
def test_a_pickle_with_a_payload_is_refused_unrun(tmp_path, how):
    path, marker = str(tmp_path / "payload.pt"), str(tmp_path / "ran")
    obj = {"config": {}, "model": _Payload(marker)}
    if how == "torch.save":
        torch.save(obj, path)
    else:
        with open(path, "wb") as f:
            pickle.dump(obj, f, protocol=int(how[-1]))
    with pytest.raises(CheckpointError, match=f"^{path}: .*refused") as e:
        load_checkpoint(path)
    assert e.value.path == path
    assert not os.path.exists(marker)


def test_a_checkpoint_of_the_other_kind_is_named(tmp_path):
    release = os.path.join(ROOT, "export", "checkpoints", "umcvae_bandai10.pt")
    with pytest.raises(CheckpointError, match=f"^{release}: is not an action recognizer checkpoint"):
        load_recognizer(release)
    path = str(tmp_path / "list.pt")
    torch.save([1, 2], path)
    with pytest.raises(CheckpointError, match=r"holds a list, expected a UM-CVAE checkpoint"):
        load_checkpoint(path)
