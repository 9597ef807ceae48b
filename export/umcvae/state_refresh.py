"""The state refresh of a sequence (ours, issue 17): over each transition the decoder's GRU state is
pulled toward the state a clip of the next segment starts from.

A sequence decoded in one pass carries the GRUs' state from segment to segment; a decoder trained on
64-frame windows holds that state for one segment, and later segments lose their action (a walk
stepping like the turn before it, docs/experiments.md "It is the carried state"). Here the
transition's frames are decoded one at a time, and before each of them every layer's state h
becomes (1 - f) h + f s_next, where s_next is the decoder's start state for the next segment's z'
(TemporalDecoder.start_state of gamma_next * z + beta_next) and f = 1 - (1 - fraction)^(1/n) for an
n-frame transition, so that (1 - fraction) of the carried state is left at the transition's end.
The frames between transitions are decoded in one piece each, from the state the piece before
left. With fraction 0 the pieces give the motion of one pass; a transition of 0 frames refreshes
nothing. The exported decoder takes the state, the target's z' and f as inputs (umcvae.export) and
the page steps the same plan (web/generator/stateRefresh.ts).
"""
from __future__ import annotations

from typing import Callable

import numpy as np
import torch

from umcvae.evaluate.sequence_ops import layout, window
from umcvae.model.temporal_decoder import film
from umcvae.onnx_feeds import modulate

# Half of the carried state replaced over each transition: on 40 six-segment sequences it recovered
# segments 2-6 from 65% to 81% recognizer accuracy for 8% more seam jerk; a full refresh gave 84%
# for 84% more jerk (docs/experiments.md, "Refreshing the state at each transition").
STATE_REFRESH = {"fraction": 0.5}

# (z [B, D], gamma [B, t, D], beta [B, t, D], clock [t, 3], state [L, B, H], state_z [B, D], pull)
#   -> (motion [B, t, C], state after the last frame [L, B, H])
Step = Callable[[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, float],
                tuple[np.ndarray, np.ndarray]]


class StatefulDecoder(torch.nn.Module):
    """The exported graph's signature: (z, gamma, beta, clock [T, 3], state [L, B, H], state_z [B, D],
    pull [1]) -> (motion, state_out); T is the clock's length. The GRUs start from
    (1 - pull) * state + pull * start_state(state_z): a clip passes zeros, its first frame's z' and
    pull 1 (a clip's start state); a sequence's pieces pass the state the previous piece returned."""

    def __init__(self, decoder: torch.nn.Module):
        super().__init__()
        self.decoder = decoder

    def forward(self, z, gamma, beta, clock, state, state_z, pull):
        start = self.decoder.start_state(state_z)
        h0 = (1 - pull) * state + pull * (torch.zeros_like(state) if start is None else start)
        return self.decoder.decode_from_state(film(z[:, None, :], gamma, beta), z, None, clock, h0)


def torch_step(decoder: torch.nn.Module) -> "Step":
    """A TemporalDecoder as a Step (numpy in and out)."""
    graph = StatefulDecoder(decoder).eval()

    def step(z, gamma, beta, clock, state, state_z, pull):
        t = lambda x: torch.from_numpy(np.ascontiguousarray(x, np.float32))  # noqa: E731
        with torch.no_grad():
            motion, out = graph(t(z), t(gamma), t(beta), t(clock), t(state), t(state_z), torch.tensor([float(pull)]))
        return motion.numpy(), out.numpy()
    return step


def onnx_step(session) -> "Step":
    """An onnxruntime session of decoder.onnx (with the state inputs) as a Step."""
    from umcvae.onnx_feeds import decoder_feeds

    def step(z, gamma, beta, clock, state, state_z, pull):
        feeds = decoder_feeds(session, z, gamma, beta, gamma.shape[1], clock, (state, state_z, pull))
        motion, out = session.run(["motion", "state_out"], feeds)
        return motion, out
    return step


def per_frame_pull(frames: int, fraction: float) -> float:
    """The pull f per frame that leaves (1 - fraction) of the state after `frames` frames."""
    if not 0.0 <= fraction <= 1.0:
        raise ValueError(f"the refresh fraction must be in [0, 1], got {fraction}")
    if frames <= 0 or fraction == 0.0:
        return 0.0
    return 1.0 - (1.0 - fraction) ** (1.0 / frames)


def refresh_plan(frames, transition: int, fraction: float = STATE_REFRESH["fraction"]) -> list[tuple[int, int, int, float]]:
    """Segment lengths -> the pieces (start, end, target segment, pull) that cover the sequence in
    order: each transition's frames one by one, pulled toward the next segment, the frames between
    in one piece (pull 0). The first piece's pull is 1: it starts from segment 0's start state, as
    a clip does. The target is the segment whose z' gives the state pulled toward."""
    frames = [int(f) for f in frames]
    starts, seams = layout(frames, transition)
    total = int(sum(frames))
    target = np.zeros(total, np.int64)
    for k, (s, f) in enumerate(zip(starts, frames)):
        target[s:s + f] = k
    pull = np.zeros(total)
    for k, seam in enumerate(seams):
        lo, hi = window(seam)
        pull[lo:hi] = per_frame_pull(hi - lo, fraction)
        target[lo:hi] = k + 1
    pieces: list[tuple[int, int, int, float]] = []
    for t in range(total):
        if pull[t] == 0.0 and pieces and pieces[-1][3] == 0.0 and pieces[-1][1] == t:
            pieces[-1] = (pieces[-1][0], t + 1, pieces[-1][2], 0.0)
        else:
            pieces.append((t, t + 1, int(target[t]), float(pull[t])))
    if pieces:
        pieces[0] = (pieces[0][0], pieces[0][1], 0, 1.0)
    return pieces


def refreshed_pass(step: Step, z: np.ndarray, rows: np.ndarray, film: np.ndarray, clock: np.ndarray, frames,
                   transition: int, state_shape: tuple[int, int], fraction: float = STATE_REFRESH["fraction"]) -> np.ndarray:
    """z [B, D], rows [B, S, 2D] (each segment's FiLM row), film [B, T, 2D] (the schedule), clock
    [T, 3] -> motion [B, T, C] decoded piece by piece (refresh_plan), each piece from the state the
    one before left. state_shape: (GRU layers, hidden)."""
    d = z.shape[1]
    layers, hidden = state_shape
    state = np.zeros((layers, len(z), hidden), np.float32)
    out = []
    for a, b, target, pull in refresh_plan(frames, transition, fraction):
        row = rows[:, target]
        state_z = modulate(z, row[:, :d], row[:, d:])
        motion, state = step(z, film[:, a:b, :d], film[:, a:b, d:], clock[a:b], state, state_z, pull)
        out.append(motion)
    return np.concatenate(out, axis=1)
