"""One row of the metrics table: FID_tr, FID_te, accuracy, diversity, multimodality, 20 seeds.

Protocol (Action2Motion / ACTOR / UM-CVAE, method-notes.md): the recognizer trained on real data
gives 30-d features; for every repetition s the generator makes one sample per real training
sequence with the same label and the same (window) length; FID_tr compares them with windows of the
training clips, FID_te with windows of the test clips; accuracy is the recognizer's on the
requested labels; diversity uses 200 random pairs, multimodality 20 pairs per action. Real windows
start at a random frame drawn per repetition (the same cuts for every row of one repetition).
The "real" row puts a second random cut of the test clips in the place of the generated samples:
FID_tr = test vs train, FID_te = test vs test (the noise floor of the protocol).
"""
from dataclasses import dataclass, field

import numpy as np

from umcvae.evaluate import metrics
from umcvae.evaluate.recognizer import extract
from umcvae.evaluate.windows import real_windows


@dataclass
class RealData:
    frames: np.ndarray  # [F, 147]
    clip_start: np.ndarray
    clip_length: np.ndarray
    action: np.ndarray  # [C]
    train: np.ndarray  # clip indices
    test: np.ndarray
    cache: dict = field(default_factory=dict, repr=False)


def features_of(poses: np.ndarray, recognizer, joints_fn) -> tuple[np.ndarray, np.ndarray]:
    """poses [N, T, 147] -> (logits, features) through forward kinematics and the recognizer."""
    return extract(recognizer, joints_fn(poses))


CUTS = ("train", "test", "test2")  # drawn in this order from one generator per repetition


def real_features(real: RealData, recognizer, joints_fn, rep: int, length: int, seed: int,
                  needed=CUTS) -> dict:
    """Features of the real train / test / second-test cuts of one repetition (cached).

    The cuts are always drawn in CUTS order, so asking for fewer gives the same windows; only the
    needed ones go through forward kinematics and the recognizer.
    """
    key = (rep, length, seed)
    cached = real.cache.setdefault(key, {})
    if not set(needed) <= set(cached):
        rng = np.random.default_rng([seed, rep, 0])
        for name in CUTS:
            clips = real.train if name == "train" else real.test
            poses = real_windows(real.frames, real.clip_start, real.clip_length, clips, length, rng)
            if name in needed and name not in cached:
                cached[name] = features_of(poses, recognizer, joints_fn)
    return cached


def evaluate_row(generator, real: RealData, recognizer, joints_fn, reps: int, length: int,
                 seed: int = 0, div_pairs: int = 200, mm_pairs: int = 20, labels_from: str = "train") -> dict:
    """generator: object with generate(actions [N], length, rng) -> [N, length, 147]; None = real row."""
    per_metric = {k: [] for k in ("fid_tr", "fid_te", "acc", "div", "mm")}
    for s in range(reps):
        feats_real = real_features(real, recognizer, joints_fn, s, length, seed)
        rng = np.random.default_rng([seed, s, 1])
        if generator is None:
            labels = real.action[real.test]
            logits, feats = feats_real["test2"]
        else:
            labels = real.action[real.train if labels_from == "train" else real.test]
            logits, feats = features_of(generator.generate(labels, length, rng), recognizer, joints_fn)
        per_metric["fid_tr"].append(metrics.frechet_distance(feats, feats_real["train"][1]))
        per_metric["fid_te"].append(metrics.frechet_distance(feats, feats_real["test"][1]))
        per_metric["acc"].append(metrics.accuracy(logits, labels))
        per_metric["div"].append(metrics.diversity(feats, rng, div_pairs))
        per_metric["mm"].append(metrics.multimodality(feats, labels, rng, mm_pairs))
    return {k: metrics.mean_ci95(v) for k, v in per_metric.items()}
