"""umcvae.data.real_clips: the real test clips the page shows beside generated ones."""
import json
import os

import numpy as np
import pytest

from umcvae.data.real_clips import clip_window, main, write_real_clips
from umcvae.io_utils import sha256_file
from umcvae.skeleton import POSE_CHANNELS, TRANSLATION_SLICE

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
COMMITTED = os.path.join(REPO, "public", "models", "real_clips")
DATA = os.path.join(REPO, "data", "bandai10.npz")
# bandai18's own set, in its model folder (the page prefers a model's own)
COMMITTED_18 = os.path.join(REPO, "public", "models", "bandai18", "real_clips")
DATA_18 = os.path.join(REPO, "data", "bandai18.npz")


def test_the_window_is_the_middle_with_the_path_from_its_first_frame():
    frames = np.arange(100 * POSE_CHANNELS, dtype=np.float32).reshape(100, POSE_CHANNELS)
    w, start = clip_window(frames, 60)
    assert start == 20 and w.shape == (60, POSE_CHANNELS)
    x = TRANSLATION_SLICE.start
    assert w[0, x] == 0 and w[0, x + 2] == 0 and w[0, x + 1] == frames[20, x + 1]
    short, start = clip_window(frames[:30], 60)
    assert start == 0 and len(short) == 30


@pytest.mark.parametrize("committed", [COMMITTED, COMMITTED_18])
def test_the_committed_clips_match_their_index(committed):
    with open(os.path.join(committed, "clips.json")) as f:
        index = json.load(f)
    path = os.path.join(committed, "clips.bin")
    assert index["license"] == "CC BY-NC 4.0" and "Bandai Namco" in index["credit"]
    assert index["files"]["clips.bin"] == {"bytes": os.path.getsize(path), "sha256": sha256_file(path)}
    frames = sum(c["frames"] for c in index["clips"])
    assert os.path.getsize(path) == frames * POSE_CHANNELS * 2
    assert os.path.getsize(path) <= 3 * 2**20
    pairs = {(c["action"], c["style"]) for c in index["clips"]}
    assert len(pairs) == len(index["clips"])  # one per action and style


@pytest.mark.parametrize("data, committed", [(DATA, COMMITTED), (DATA_18, COMMITTED_18)])
def test_the_command_remakes_the_committed_bytes(tmp_path, data, committed):
    if not os.path.exists(data):
        pytest.skip(f"{data} is not prepared here")
    write_real_clips(data, str(tmp_path))
    for name in ("clips.bin", "clips.json"):
        assert open(tmp_path / name, "rb").read() == open(os.path.join(committed, name), "rb").read(), name


def test_bad_arguments_are_refused(capsys):
    assert main(["--frames", "4"]) == 2
    assert "--frames" in capsys.readouterr().err
