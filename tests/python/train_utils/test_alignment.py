"""The aligned pose target (train.align_frames): the choice of shift and the windows it chooses from."""
import numpy as np
import pytest
import torch

from umcvae.train_utils.alignment import aligned_target
from umcvae.train_utils.data import load_clips
from umcvae.train_utils.synthetic import make_synthetic_dataset
from umcvae.train_utils.windows import WindowBatches, canonicalize


@pytest.fixture(scope="module")
def dataset(tmp_path_factory):
    path = str(tmp_path_factory.mktemp("data") / "synthetic.npz")
    make_synthetic_dataset(path)
    return path


def test_the_best_fitting_valid_shift_is_chosen():
    t = torch.arange(40, dtype=torch.float32)
    wave = torch.sin(2 * torch.pi * t / 10)[:, None].expand(-1, 3)  # a 10-frame cycle
    targets = torch.stack([wave[s:s + 20] for s in range(8)])[None]  # shifts 0..7
    recon = wave[3:23][None]  # the same motion 3 frames later
    valid = torch.ones(1, 8, dtype=torch.bool)
    target, shift = aligned_target(recon, targets, valid)
    assert int(shift) == 3 and torch.equal(target, targets[:, 3])
    valid[0, 3] = False  # past the clip's end: never chosen
    _, shift = aligned_target(recon, targets, valid)
    assert int(shift) != 3


def test_a_static_pose_gains_nothing_from_alignment_but_a_moving_one_does():
    t = torch.arange(60, dtype=torch.float32)
    wave = torch.sin(2 * torch.pi * t / 12)[:, None]
    targets = torch.stack([wave[s:s + 40] for s in range(13)])[None]
    valid = torch.ones(1, 13, dtype=torch.bool)
    still = torch.zeros(1, 40, 1)
    moving = wave[7:47][None]  # the right motion at another phase
    plain = lambda r: float(((r - targets[:, 0]) ** 2).mean())  # noqa: E731
    aligned = lambda r: float(((r - aligned_target(r, targets, valid)[0]) ** 2).mean())  # noqa: E731
    assert plain(moving) > plain(still)  # pose L2 to one window prefers no motion ...
    assert aligned(moving) < 1e-10 < aligned(still)  # ... the aligned target the motion


def test_bad_shapes_are_refused():
    with pytest.raises(ValueError, match="targets"):
        aligned_target(torch.zeros(2, 8, 3), torch.zeros(2, 8, 3), torch.ones(2, 1, dtype=torch.bool))
    with pytest.raises(ValueError, match="shift-0"):
        aligned_target(torch.zeros(2, 8, 3), torch.zeros(2, 4, 8, 3), torch.zeros(2, 4, dtype=torch.bool))


def test_windows_give_the_later_windows_canonicalised_and_masked(dataset):
    clips = load_clips(dataset, "train")
    plain = WindowBatches(clips, 32, 4, seed=0)
    aligned = WindowBatches(clips, 32, 4, seed=0, align_frames=6, canonical=False)
    motion, _, idx, targets, valid = aligned.batch_with_targets(0, 0)
    assert targets.shape == (4, 7, 32, 147) and valid.shape == (4, 7) and valid[:, 0].all()
    assert torch.equal(motion, targets[:, 0])
    assert torch.equal(targets[:, 3, :-3], targets[:, 0, 3:])  # shift 3 starts 3 frames later
    lengths = clips.length[idx.numpy()]
    assert (valid.sum(1).numpy() == np.minimum(7, np.maximum(lengths - 32 + 1, 1))).all()
    canon = WindowBatches(clips, 32, 4, seed=0, align_frames=6)
    _, _, _, c_targets, _ = canon.batch_with_targets(0, 0)
    assert torch.allclose(c_targets[:, 5], canonicalize(targets[:, 5]), atol=1e-6)
    assert plain.batch_with_targets(0, 0)[3] is None  # align_frames 0: the windows as before
