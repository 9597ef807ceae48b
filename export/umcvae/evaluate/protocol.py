"""One row of the metrics table: FID_tr, FID_te, accuracy, diversity, multimodality, 20 seeds.

Protocol (Action2Motion / ACTOR / UM-CVAE): the recognizer trained on real data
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
from umcvae.evaluate.dynamics import dynamics, mean_over_reps
from umcvae.evaluate.recognizer import extract
from umcvae.evaluate.windows import real_window_joints, window_frames


@dataclass
class RealData:
    frames: np.ndarray  # [F, 147]
    clip_start: np.ndarray
    clip_length: np.ndarray
    action: np.ndarray  # [C]
    train: np.ndarray  # clip indices
    test: np.ndarray
    cache: dict = field(default_factory=dict, repr=False)
    joints: np.ndarray | None = field(default=None, repr=False)  # [F, 24, 3], see joints_of_every_frame
    names: tuple = ()  # action names, by label


def joints_of_every_frame(real: RealData, joints_fn) -> np.ndarray:
    """Forward kinematics of every real frame, once (windows.real_window_joints cuts from it)."""
    if real.joints is None:
        real.joints = joints_fn(real.frames[None])[0]
    return real.joints


def features_of(poses: np.ndarray, recognizer, joints_fn) -> tuple[np.ndarray, np.ndarray]:
    """poses [N, T, 147] -> (logits, features) through forward kinematics and the recognizer."""
    return extract(recognizer, joints_fn(poses))


def real_cut_joints(real: RealData, joints_fn, clips: np.ndarray, length: int, rng) -> np.ndarray:
    return real_window_joints(joints_of_every_frame(real, joints_fn), real.frames, real.clip_start,
                              real.clip_length, clips, length, rng)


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
            if name in needed and name not in cached:
                joints = real_cut_joints(real, joints_fn, clips, length, rng)
                cached[name] = extract(recognizer, joints)
                if name == "test2":  # the real row's dynamics (umcvae.evaluate.dynamics)
                    cached["test2_dynamics"] = dynamics(joints, real.action[clips], real.names)
            else:  # the same draws, so the later cuts do not depend on what is needed
                window_frames(real.clip_start, real.clip_length, clips, length, rng)
    return cached


METRICS = ("fid_tr", "fid_te", "acc", "div", "mm")


def evaluate_rep(generator, real: RealData, recognizer, joints_fn, rep: int, length: int, seed: int = 0,
                 div_pairs: int = 200, mm_pairs: int = 20, labels_from: str = "train") -> dict:
    """Repetition `rep` of one row -> {metric: value}. Every draw is keyed by (seed, rep), so the
    repetitions of a row can run in any order and in any process.

    generator: object with generate(actions [N], length, rng) -> [N, length, 147]; None = real row."""
    feats_real = real_features(real, recognizer, joints_fn, rep, length, seed)
    rng = np.random.default_rng([seed, rep, 1])
    if generator is None:
        labels = real.action[real.test]
        logits, feats = feats_real["test2"]
        dyn = feats_real["test2_dynamics"]
    else:
        labels = real.action[real.train if labels_from == "train" else real.test]
        if hasattr(generator, "generate_joints"):  # the motion steps have the joints already
            joints = generator.generate_joints(labels, length, rng)[1]
        else:
            joints = joints_fn(generator.generate(labels, length, rng))
        logits, feats = extract(recognizer, joints)
        dyn = dynamics(joints, labels, real.names)
    return {"dynamics": dyn, "acc_by_action": accuracy_by_action(logits, labels, real.names), "fid_tr": metrics.frechet_distance(feats, feats_real["train"][1]),
            "fid_te": metrics.frechet_distance(feats, feats_real["test"][1]),
            "acc": metrics.accuracy(logits, labels),
            "div": metrics.diversity(feats, rng, div_pairs),
            "mm": metrics.multimodality(feats, labels, rng, mm_pairs)}


def accuracy_by_action(logits: np.ndarray, labels: np.ndarray, names) -> dict:
    """{action name: the recognizer's accuracy on that action's samples} (the actions present)."""
    return {str(names[a]): metrics.accuracy(logits[labels == a], labels[labels == a]) for a in np.unique(labels)}


def summarise(per_rep: list[dict]) -> dict:
    """[{metric: value}] of the repetitions (in repetition order) -> {metric: {mean, ci95}}, and
    "dynamics": the per-action dynamics averaged over the repetitions."""
    out = {k: metrics.mean_ci95([r[k] for r in per_rep]) for k in METRICS}
    if all("dynamics" in r for r in per_rep):
        out["dynamics"] = mean_over_reps([r["dynamics"] for r in per_rep])
    if all("acc_by_action" in r for r in per_rep):  # mean over the repetitions
        out["acc_by_action"] = {a: float(np.mean([r["acc_by_action"][a] for r in per_rep]))
                                for a in per_rep[0]["acc_by_action"]}
    return out


def evaluate_row(generator, real: RealData, recognizer, joints_fn, reps: int, length: int,
                 seed: int = 0, **kw) -> dict:
    """Repetitions 0..reps-1 of one row, in this process -> {metric: {mean, ci95}}."""
    return summarise([evaluate_rep(generator, real, recognizer, joints_fn, s, length, seed, **kw)
                      for s in range(reps)])
