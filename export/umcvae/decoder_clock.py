"""The decoder's clock past its training window: cyclic actions restart their time encoding.

The decoder reads each frame's time t through a sinusoidal encoding (model.temporal_decoder) and was
trained on 64-frame windows only. On a plain clock (t = 0..T-1) the generations of the shipped model
lose their motion at t >= 56: a waving hand drops at frames 56-66 of every generation, and walks,
runs and waves nearly stop after frame 70 (docs/experiments.md, "The clock past the training
window"). For the actions that repeat a cycle (steps, swings), the clock therefore goes back in time
every `restart_every` frames, blending the encoding from t to the restarted t over `crossfade`
frames, the way a sequence's clock moves between segments; the recurrent state carries the motion
through. The actions with a time course of their own (a turn, raising a hand once) keep the plain
clock: restarted, they repeat their course (a raise-up becomes a wave, a turn a walk).

The page applies the same clock (web/generator/clock.ts) from the manifest's "clock" settings,
which umcvae.export writes from CLOCK.
"""
from __future__ import annotations

import numpy as np

# Restart every 48 frames over 8 (the time encoding stays below t = 56, where the plain clock's
# waving hand drops): in frames 68-132 of 200-frame clips the walks' and runs' steps per second go
# from 0.10x real (plain clock) to 1.00x and the waves' wrist speed from 0.30x to 0.80x
# (python -m umcvae.evaluate.long_clips). Every 40 over 12 did as well past frame 64 but cost the
# 64-frame evaluation more (one repetition, decoder alone: FID_tr 0.216 against 0.065); every 32
# the steps fell to 1.6-1.7 per second, every 48 over 12 (t up to 60) the drop came back
# (docs/experiments.md, "The clock past the training window").
CLOCK = {"restart_every": 48, "crossfade": 8,
         "cyclic_actions": ["walk", "run", "wave-both-hands", "wave-left-hand", "wave-right-hand"]}


AFTER = 4  # frames after a restart's crossfade that must be inside the clip and free of transitions


def plain_clock(frames: int) -> np.ndarray:
    """One clip's clock, float32 [T, 3]: (t, t, 0) for t = 0..T-1."""
    t = np.arange(int(frames), dtype=np.float32)
    return np.stack((t, t, np.zeros_like(t)), axis=1)


def restart_clock(clock: np.ndarray, restart_every: int, crossfade: int, cyclic: np.ndarray | None = None) -> np.ndarray:
    """clock [T, 3] (t, t_next, w) -> the same clock with the time of each stretch outside the
    transitions (w = 0) restarted whenever it reaches `restart_every`: over the next `crossfade`
    frames (t, t - s, (k + 0.5) / crossfade) with s the restart's frame, then t - s. A restart begins
    only where `cyclic` [T] (bool, default all) is true and the next `crossfade` + AFTER frames are
    inside the clip and free of transitions (the root continuation fits the path on the frames
    after a blend: a restart cut off by the clip's end or a transition slid the root back
    unmended); a transition takes over as it is (its next segment's time counts from its own
    start). Mirrors web/generator/clock.ts restartClock."""
    clock = np.asarray(clock, dtype=np.float64)
    if clock.ndim != 2 or clock.shape[1] != 3:
        raise ValueError(f"expected a clock [T, 3], got {clock.shape}")
    if int(restart_every) < 1 or int(crossfade) < 1:
        raise ValueError(f"restart_every and crossfade must be >= 1, got {restart_every} and {crossfade}")
    frames = len(clock)
    cyclic = np.ones(frames, dtype=bool) if cyclic is None else np.asarray(cyclic, dtype=bool)
    if cyclic.shape != (frames,):
        raise ValueError(f"cyclic must be [T] = [{frames}], got {cyclic.shape}")
    free = clock[:, 2] == 0
    out = clock.copy()
    shift = start = 0.0
    left = 0
    after_transition = False
    for i in range(frames):
        t, t_next, w = clock[i]
        if not free[i]:
            out[i] = (t - shift, t_next, w)
            after_transition, left = True, 0
            continue
        if after_transition:  # the next segment's own time, from its transition's start
            shift, after_transition = 0.0, False
        if left == 0 and t - shift >= restart_every and cyclic[i] and i + crossfade + AFTER <= frames \
                and free[i:i + crossfade + AFTER].all():
            start, left = t, int(crossfade)
        if left:
            out[i] = (t - shift, t - start, (crossfade - left + 0.5) / crossfade)
            left -= 1
            if left == 0:
                shift = start
        else:
            out[i] = (t - shift, t - shift, 0.0)
    return out.astype(np.float32)


def clip_clock_for(frames: int, cyclic: bool, settings: dict | None = CLOCK) -> np.ndarray:
    """The clock of one clip of an action: restarted if the action is cyclic and settings are given."""
    clock = plain_clock(frames)
    if not cyclic or settings is None:
        return clock
    return restart_clock(clock, settings["restart_every"], settings["crossfade"])


def clock_settings(action_names) -> dict:
    """CLOCK for a model's actions: the cyclic ones it has (the manifest's "clock")."""
    names = [str(a) for a in action_names]
    return {**CLOCK, "cyclic_actions": [a for a in CLOCK["cyclic_actions"] if a in names]}


def cyclic_ids(settings: dict | None, action_names) -> set[int]:
    """The ids of the actions whose clips restart their clock (none without settings)."""
    if settings is None:
        return set()
    names = [str(a) for a in action_names]
    return {names.index(a) for a in settings["cyclic_actions"] if a in names}
