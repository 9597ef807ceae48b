"""The learning-rate schedule and the step count a wall-clock budget buys."""
from __future__ import annotations

import math

from umcvae.train_utils.config import TrainConfig


def learning_rate(step: int, planned_steps: int, tc: TrainConfig) -> float:
    """Linear warm-up, `lr` held for lr_hold_steps, then cosine decay from `lr_after_hold` (null: lr)
    to that times min_lr_ratio at planned_steps."""
    if step < tc.warmup_steps:
        return tc.lr * (step + 1) / tc.warmup_steps
    start = tc.warmup_steps + tc.lr_hold_steps
    if step < start:
        return tc.lr
    peak = tc.lr if tc.lr_after_hold is None else tc.lr_after_hold
    progress = min(1.0, (step - start) / max(1, planned_steps - start))
    return peak * (tc.min_lr_ratio + (1 - tc.min_lr_ratio) * 0.5 * (1 + math.cos(math.pi * progress)))


def plan_steps(tc: TrainConfig, seconds_per_step: float | None, step: int = 0, elapsed_s: float = 0.0) -> int:
    """The step count the schedule runs over: max_steps, or what `minutes` buys if fewer
    (the steps done so far plus the rest of the budget at the measured rate)."""
    if tc.minutes is None or seconds_per_step is None:
        return tc.max_steps
    more = int(max(0.0, tc.minutes * 60 - elapsed_s) / seconds_per_step)
    return max(step + 1, min(tc.max_steps, step + more))
