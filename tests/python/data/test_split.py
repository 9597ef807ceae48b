"""Deterministic stratified split."""
from pathlib import Path

import numpy as np
import pytest

from umcvae.data.prepare import ClipRef, split_clips
from umcvae.data.split import stratified_split


def clips_like_bandai():
    out = []
    for a in ("walk", "run", "wave-left-hand"):
        for s, n in (("normal", 23), ("active", 31), ("elderly", 9)):
            out += [ClipRef(Path(f"dataset-2_{a}_{s}_{k:03d}.bvh"), 2, a, s) for k in range(n)]
    for a in ("bow", "guide"):  # dataset-1: one clip per style
        for s in ("normal", "angry", "sad", "happy", "proud", "old", "tired", "giant",
                  "musical", "childish", "chimpira", "masculinity", "feminine", "active", "sad2"):
            out.append(ClipRef(Path(f"dataset-1_{a}_{s}_001.bvh"), 1, a, s))
    return out


def test_split_is_deterministic_and_order_free():
    clips = clips_like_bandai()
    a = split_clips(clips)
    np.testing.assert_array_equal(a, split_clips(clips))
    perm = np.random.default_rng(0).permutation(len(clips))
    b = split_clips([clips[i] for i in perm])
    np.testing.assert_array_equal(b, a[perm])


def test_split_is_stratified_about_80_20():
    clips = clips_like_bandai()
    split = split_clips(clips)
    for action in ("walk", "run", "wave-left-hand", "bow", "guide"):
        m = np.array([c.content == action for c in clips])
        assert split[m].sum() == round(0.2 * m.sum())
        for style in ("normal", "active", "elderly"):
            g = m & np.array([c.style == style for c in clips])
            if g.sum() >= 5:
                assert abs(split[g].mean() - 0.2) < 0.1
    assert split[[c.content == "bow" for c in clips]].sum() == 3


def test_clip_keeps_its_side_when_other_parts_join():
    clips = clips_like_bandai()
    only2 = [c for c in clips if c.part == 2]
    np.testing.assert_array_equal(split_clips(only2), split_clips(clips)[: len(only2)])


def test_generic_split_rejects_duplicates():
    with pytest.raises(ValueError):
        stratified_split(["a", "a"], [0, 0], [0, 0])
