"""train_utils.windows (test_windows.py is evaluate.windows's): the training windows (crops, padding, overhang, repeats, mirroring, canonical form)."""
import numpy as np
import pytest
import torch

from umcvae.data.mirror import mirror_frames
from umcvae.train_utils.config import Config
from umcvae.train_utils.data import identity_pose, load_clips
from umcvae.train_utils.synthetic import make_synthetic_dataset
from umcvae.train_utils.windows import WindowBatches, canonicalize

torch.set_num_threads(1)


@pytest.fixture(scope="module")
def dataset(tmp_path_factory):
    path = str(tmp_path_factory.mktemp("data") / "synthetic.npz")
    make_synthetic_dataset(path)
    return path


def test_windows_pad_short_clips_and_start_canonical(dataset):
    clips = load_clips(dataset, "train", mirror=True)
    batches = WindowBatches(clips, 64, 4, seed=0, mirror=True)
    motion, action, clip, valid = batches.batch(0, 0)
    assert motion.shape == (4, 64, 147) and valid.shape == (4, 64)
    assert torch.allclose(motion[:, 0, [144, 146]], torch.zeros(4, 2), atol=1e-6)
    m2 = batches.batch(0, 0)[0]
    assert torch.equal(motion, m2)  # a batch is a function of (epoch, index)
    # a clip shorter than the window ends with copies of its last frame
    short = WindowBatches(clips, 200, 4, seed=0, canonical=False)
    m, _, idx, valid = short.batch(0, 0)
    n = int(clips.length[idx[0]])
    assert torch.equal(m[0, n:], m[0, n - 1:n].expand(200 - n, -1))
    assert valid[0, :n].all() and not valid[0, n:].any()  # the padding is marked
    # train.prior_decode_frames: the clip's next frames after each window, its start drawn as without them
    plain = WindowBatches(clips, 16, 4, seed=0, canonical=False)
    m, _, idx, _ = plain.batch(0, 0)
    longer = WindowBatches(clips, 16, 4, seed=0, canonical=False, continuation_frames=32)
    m2, _, idx2, valid2 = longer.batch(0, 0)
    assert m2.shape == (4, 48, 147) and torch.equal(idx2, idx) and torch.equal(m2[:, :16], m)
    for b in range(4):  # the frames that follow the window in its clip, then its last frame as padding
        start = int(torch.nonzero((clips.frames[clips.start[idx[b]]:clips.start[idx[b]] + clips.length[idx[b]]]
                                   == m[b, 0]).all(1))[0])
        n = min(48, int(clips.length[idx[b]]) - start)
        assert torch.equal(m2[b, :n], clips.frames[clips.start[idx[b]] + start:clips.start[idx[b]] + start + n])
        assert valid2[b, :n].all() and not valid2[b, n:].any()


def test_windows_with_an_overhang_run_past_either_end_of_their_clip_the_rest_padding(dataset):
    """train.window_overhang: a window may start up to N frames before its clip and end up to N
    after it; the frames outside are the clip's first or last frame, valid False; every window keeps
    window - N frames of its clip, and the clip's first frame falls at every one of the window's
    first N + 1 frames."""
    clips = load_clips(dataset, "train", mirror=False)
    batches = WindowBatches(clips, 16, 4, seed=0, canonical=False, overhang=12)
    first_at = set()
    for index in range(batches.batches_per_epoch):
        for epoch in range(20):
            m, _, idx, valid = batches.batch(epoch, index)
            for b in range(4):
                v = valid[b].numpy()
                frames = clips.frames[clips.start[idx[b]]:clips.start[idx[b]] + clips.length[idx[b]]]
                inside = np.flatnonzero(v)
                assert len(inside) >= 4 and (np.diff(inside) == 1).all()  # one run of the clip's frames
                lead, tail = inside[0], inside[-1]
                assert torch.equal(m[b, :lead], frames[:1].expand(lead, -1)) or lead == 0
                assert torch.equal(m[b, tail + 1:], frames[-1:].expand(15 - tail, -1)) or tail == 15
                if lead > 0:
                    assert torch.equal(m[b, lead], frames[0])
                    first_at.add(int(lead))
                elif torch.equal(m[b, 0], frames[0]):
                    first_at.add(0)
    assert first_at == set(range(13))
    short = WindowBatches(clips, 200, 4, seed=0, canonical=False, overhang=199)  # longer than every clip
    for index in range(short.batches_per_epoch):
        assert short.batch(0, index)[3].any(1).all()  # each window keeps a frame of its clip
    with pytest.raises(ValueError, match="overhang"):
        WindowBatches(clips, 16, 4, seed=0, overhang=16)
    with pytest.raises(ValueError, match="window_overhang"):
        Config.from_dict({"train": {"window_overhang": 64}})


def test_action_repeats_put_each_clip_of_an_action_that_many_times_in_an_epoch(dataset):
    clips = load_clips(dataset, "train", mirror=False)
    plain = WindowBatches(clips, 32, 2, seed=0, canonical=False)
    repeats = np.ones(len(clips.action_names), np.int64)
    repeats[1] = 3
    heavy = WindowBatches(clips, 32, 2, seed=0, canonical=False, repeats=repeats)
    seen = np.concatenate([heavy.batch(0, i)[2].numpy() for i in range(heavy.batches_per_epoch)])
    counts = np.bincount(seen, minlength=len(clips))
    expected = np.where(clips.action == 1, 3, 1)
    usable = heavy.batches_per_epoch * 2  # drop_last: the epoch's last partial batch is left out
    assert usable >= len(heavy.pool) - 1 and (counts <= expected).all() and counts.sum() == usable
    assert heavy.batches_per_epoch > plain.batches_per_epoch
    assert (heavy.batch(0, 0)[2] == heavy.batch(0, 0)[2]).all()  # deterministic


def test_mirroring_twice_is_identity_and_canonical_heading_is_forward():
    frames = torch.from_numpy(np.load if False else identity_pose(3).numpy())
    x = torch.randn(2, 10, 147)
    x[..., :144] = identity_pose(20).reshape(2, 10, 147)[..., :144] + 0.1 * torch.randn(2, 10, 144)
    from umcvae.body.rotation import matrix_to_rot6d, rot6d_to_matrix
    x[..., :144] = matrix_to_rot6d(rot6d_to_matrix(x[..., :144].reshape(2, 10, 24, 6))).reshape(2, 10, 144)
    assert torch.allclose(mirror_frames(mirror_frames(x)), x, atol=1e-5)
    c = canonicalize(x)
    fwd = rot6d_to_matrix(c[:, 0, 0:6])[:, :, 2]
    assert torch.allclose(fwd[:, 0], torch.zeros(2), atol=1e-5) and (fwd[:, 2] > 0).all()
    assert frames.shape == (3, 147)
