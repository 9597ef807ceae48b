"""Left/right mirroring of poses in the skeleton.py layout, and of action labels.

The mirror plane is x = 0 (X is the body's left). With M = diag(-1, 1, 1):
  * joint j takes the rotation of its partner SMPL_MIRROR[j], conjugated: R'_j = M R_partner M
    (valid for LOCAL rotations because the rest pose is symmetric with world-aligned frames, and
    M R M is again a proper rotation),
  * translation: x' = -x (y, z unchanged),
  * labels: wave-left-hand <-> wave-right-hand and the like (MIRROR_PAIRS).
Mirroring twice is the identity.
"""
from __future__ import annotations

import numpy as np

from umcvae.skeleton import NUM_JOINTS, SMPL_MIRROR

MIRROR_PAIRS = (
    ("wave-left-hand", "wave-right-hand"),
    ("raise-up-left-hand", "raise-up-right-hand"),
    ("walk-turn-left", "walk-turn-right"),
    ("walk-left", "walk-right"),
)

_M = np.diag([-1.0, 1.0, 1.0])


def mirror_action_table(action_names) -> np.ndarray:
    """[A] int64: index of the action each action becomes when mirrored (itself if symmetric)."""
    names = list(action_names)
    swap = {a: b for a, b in MIRROR_PAIRS} | {b: a for a, b in MIRROR_PAIRS}
    out = []
    for n in names:
        partner = swap.get(n, n)
        out.append(names.index(partner) if partner in names else names.index(n))
    return np.asarray(out, np.int64)


def mirror_rotations(rot: np.ndarray) -> np.ndarray:
    """[..., 24, 3, 3] local rotations -> mirrored (partner joint, conjugated by M)."""
    return _M @ rot[..., list(SMPL_MIRROR), :, :] @ _M


def _mirror_channels():
    """(index [147], sign [147]): mirrored[..., c] = frames[..., index[c]] * sign[c]."""
    index, sign = [], []
    for j in range(NUM_JOINTS):
        p = SMPL_MIRROR[j]
        index += list(range(6 * p, 6 * p + 6))
        # Column k of M R M is M[k, k] * M R[:, k]: column 0 -> (x, -y, -z), column 1 -> (-x, y, z).
        sign += [1.0, -1.0, -1.0, -1.0, 1.0, 1.0]
    index += [6 * NUM_JOINTS, 6 * NUM_JOINTS + 1, 6 * NUM_JOINTS + 2]
    sign += [-1.0, 1.0, 1.0]
    return np.asarray(index, np.int64), np.asarray(sign)


MIRROR_INDEX, MIRROR_SIGN = _mirror_channels()


def mirror_frames(frames):
    """Mirror pose frames [..., 147] (numpy array or torch tensor; same type, dtype, device).

    The 6D numbers are the first two matrix columns, so mirroring is a channel permutation and
    a sign flip (MIRROR_INDEX, MIRROR_SIGN): exact, no Gram-Schmidt decode, cheap on batches.
    """
    if isinstance(frames, np.ndarray):
        return frames[..., MIRROR_INDEX] * MIRROR_SIGN.astype(frames.dtype)
    import torch  # a training batch

    index = torch.as_tensor(MIRROR_INDEX, device=frames.device)
    sign = torch.as_tensor(MIRROR_SIGN, dtype=frames.dtype, device=frames.device)
    return frames.index_select(-1, index) * sign


def mirror_window(frames, action: int, mirror_action):
    """For the training loader: (mirrored frames [T, 147], mirrored action index)."""
    return mirror_frames(frames), int(mirror_action[action])
