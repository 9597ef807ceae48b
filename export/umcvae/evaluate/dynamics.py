"""Motion dynamics: do the hands and feet move as a person's do? (the recognizer cannot tell)

Four measures of joint positions [N, T, 24, 3] (metres, Y up, 20 fps), for real windows and for
every generated row of the evaluation:

- limb speed: mean frame-to-frame step of the wrists and of the ankles relative to the pelvis
  (`umcvae.evaluate.limb_speed`'s formula), cm per frame;
- alternating steps per second (locomotion): the fore-aft separation of the two ankles along the
  body's heading (the hips' left-right axis crossed with up) changes sign, counted with a dead band
  (a step counts once the separation has passed the band on the other side);
- wrist swings per second (waves): each wrist relative to the pelvis, less its 9-frame moving
  average (what is left is the back-and-forth, not a slow sway), projected on its own main axis;
  reversals past a 2 cm dead band per second, the faster wrist of each sample. Wrist speed alone
  counts a slow sway of the raised hand as much as a wave: a 0.5 Hz sway of 10 cm is 0 swings/s;
- foot skating ratio (GMD / OmniControl's definition): the fraction of frame pairs in which a foot
  joint is below 5 cm in both frames and its horizontal speed, and that speed's 5-frame moving
  average, both exceed 0.5 m/s; either foot counts. Heights are taken above each clip's lowest joint
  (GMD's function takes them as given; HumanML3D's data, which it was written for, has each
  sequence's floor at its lowest joint): the page grounds every clip that way
  (web/viewer/motionClip.ts), and a clip whose feet sink 1-3 cm into the floor, as the decoder's do,
  would otherwise count a swing foot as on the ground (docs/experiments.md, "What the skating
  measure counts after the foot lock").
"""
from __future__ import annotations

import numpy as np

from umcvae.data.action_kinds import kind_of, limb_of
from umcvae.skeleton import SMPL_JOINTS

FPS = 20.0
STEP_DEAD_BAND_M = 0.05
SWING_DEAD_BAND_M, SWING_WINDOW = 0.02, 9
SKATE_HEIGHT_M, SKATE_SPEED_MS, SKATE_WINDOW = 0.05, 0.5, 5
_J = {name: i for i, name in enumerate(SMPL_JOINTS)}
LIMBS = {"wrists": ("left_wrist", "right_wrist"), "ankles": ("left_ankle", "right_ankle")}


def limb_steps(joints: np.ndarray, names=LIMBS["wrists"]) -> np.ndarray:
    """joints [N, T, 24, 3] in m -> [N, T - 1, len(names)]: |frame-to-frame step| of the named
    joints relative to the pelvis (joint 0), in m."""
    if joints.ndim != 4 or joints.shape[2] != len(SMPL_JOINTS) or joints.shape[1] < 2:
        raise ValueError(f"expected joints [N, T >= 2, {len(SMPL_JOINTS)}, 3], got {joints.shape}")
    rel = joints[:, :, [SMPL_JOINTS.index(n) for n in names]] - joints[:, :, :1]
    return np.linalg.norm(np.diff(rel, axis=1), axis=-1)


def limb_speed(joints: np.ndarray, names=LIMBS["wrists"]) -> np.ndarray:
    """joints [N, T, 24, 3] in m -> [N]: mean limb_steps of the named joints, in cm per frame."""
    return limb_steps(joints, names).mean((1, 2)) * 100


def _check(joints: np.ndarray) -> np.ndarray:
    joints = np.asarray(joints, dtype=np.float64)
    if joints.ndim != 4 or joints.shape[2] != len(SMPL_JOINTS) or joints.shape[3] != 3 or joints.shape[1] < 2:
        raise ValueError(f"expected joints [N, T >= 2, {len(SMPL_JOINTS)}, 3], got {joints.shape}")
    return joints


def ankle_separation(joints: np.ndarray) -> np.ndarray:
    """[N, T, 24, 3] -> [N, T]: left ankle minus right ankle along the body's heading, metres."""
    joints = _check(joints)
    lateral = joints[:, :, _J["left_hip"]] - joints[:, :, _J["right_hip"]]
    forward = np.cross(lateral, np.array([0.0, 1.0, 0.0]))
    forward[..., 1] = 0.0
    forward /= np.maximum(np.linalg.norm(forward, axis=-1, keepdims=True), 1e-9)
    diff = joints[:, :, _J["left_ankle"]] - joints[:, :, _J["right_ankle"]]
    return (diff * forward).sum(-1)


def alternating_steps(joints: np.ndarray, fps: float = FPS, dead_band: float = STEP_DEAD_BAND_M) -> np.ndarray:
    """[N, T, 24, 3] -> [N]: steps per second (sign changes of the ankle separation past +-dead_band)."""
    sep = ankle_separation(joints)
    steps = np.array([_reversals(row, dead_band) for row in sep], dtype=np.float64)
    return steps / ((sep.shape[1] - 1) / fps)


def _reversals(row: np.ndarray, dead_band: float) -> int:
    """Sign changes of a signal counted once it has passed the band on the other side."""
    count, state = 0, 0
    for v in row:
        side = 1 if v > dead_band else -1 if v < -dead_band else 0
        if side and side != state:
            count += state != 0
            state = side
    return count


def wrist_swings(joints: np.ndarray, fps: float = FPS, dead_band: float = SWING_DEAD_BAND_M,
                 window: int = SWING_WINDOW) -> np.ndarray:
    """[N, T, 24, 3] -> [N]: swings per second of the faster wrist (see the module's docstring)."""
    joints = _check(joints)
    rel = joints[:, :, [_J["left_wrist"], _J["right_wrist"]]] - joints[:, :, :1]  # [N, T, 2, 3]
    kernel = np.ones(window)
    count = np.convolve(np.ones(rel.shape[1]), kernel, mode="same")  # frames under the kernel at each t
    smooth = np.apply_along_axis(lambda s: np.convolve(s, kernel, mode="same"), 1, rel) / count[None, :, None, None]
    fast = rel - smooth
    out = np.zeros(len(rel))
    for n in range(len(rel)):
        best = 0
        for w in range(2):
            x = fast[n, :, w] - fast[n, :, w].mean(0)
            axis = np.linalg.svd(x, full_matrices=False)[2][0]
            best = max(best, _reversals(x @ axis, dead_band))
        out[n] = best
    return out / ((rel.shape[1] - 1) / fps)


def skating_ratio(joints: np.ndarray, fps: float = FPS, height: float = SKATE_HEIGHT_M,
                  speed: float = SKATE_SPEED_MS, window: int = SKATE_WINDOW) -> np.ndarray:
    """[N, T, 24, 3] -> [N]: fraction of the T - 1 frame pairs in which a foot skates."""
    joints = _check(joints)
    floor = joints[..., 1].min(axis=(1, 2))  # [N]: each clip's lowest joint
    feet = joints[:, :, [_J["left_foot"], _J["right_foot"]]]  # [N, T, 2, 3]
    horizontal = np.linalg.norm(np.diff(feet[..., [0, 2]], axis=1), axis=-1) * fps  # [N, T-1, 2]
    kernel = np.ones(window) / window
    average = np.apply_along_axis(lambda s: np.convolve(s, kernel, mode="same"), 1, horizontal)
    low = feet[..., 1] - floor[:, None, None] < height
    contact = low[:, :-1] & low[:, 1:]
    skating = contact & (horizontal > speed) & (average > speed)
    return skating.any(axis=2).mean(axis=1)


def dynamics(joints: np.ndarray, labels: np.ndarray, names) -> dict:
    """Per action: {"wrists", "ankles" (cm/frame), "skating" (ratio), "steps_per_s" (locomotion),
    "swings_per_s" (waves)}
    means over that action's samples, plus "all" for the skating ratio over every sample."""
    joints = _check(joints)
    labels = np.asarray(labels)
    speed = {limb: limb_speed(joints, js) for limb, js in LIMBS.items()}
    skate = skating_ratio(joints)
    out = {}
    for a in np.unique(labels):
        m = labels == a
        name = str(names[a])
        row = {limb: float(speed[limb][m].mean()) for limb in LIMBS}
        row["skating"] = float(skate[m].mean())
        if kind_of(name) == "locomotion":
            row["steps_per_s"] = float(alternating_steps(joints[m]).mean())
        if kind_of(name) == "waves":
            row["swings_per_s"] = float(wrist_swings(joints[m]).mean())
        out[name] = row
    out["all"] = {"skating": float(skate.mean())}
    return out


def mean_over_reps(per_rep: list[dict]) -> dict:
    """[dynamics()] of the repetitions -> the same nesting with the mean of each value."""
    keys = per_rep[0].keys()
    return {a: {k: float(np.mean([r[a][k] for r in per_rep if a in r])) for k in per_rep[0][a]} for a in keys}


def ratios_to_real(row: dict, real: dict) -> dict:
    """The shipped targets' view: each action's limb (ankles for locomotion, wrists for the rest)
    and steps or swings per second as a ratio to the real row, and the skating ratio over all to real's."""
    out = {}
    for action, values in row.items():
        if action == "all" or action not in real:
            continue
        limb = limb_of(action)
        r = {limb: values[limb] / max(real[action][limb], 1e-9)}
        for rate in ("steps_per_s", "swings_per_s"):
            if rate in values and rate in real[action]:
                r[rate] = values[rate] / max(real[action][rate], 1e-9)
        out[action] = r
    out["skating"] = row["all"]["skating"] / max(real["all"]["skating"], 1e-9)
    return out
