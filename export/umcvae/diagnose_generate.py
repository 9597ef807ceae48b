"""The diagnostic ladder's generation rung (umcvae.diagnose): a checkpoint's prior-z and
reconstructed windows scored against real ones by the limb dynamics."""
from __future__ import annotations

import numpy as np
import torch

from umcvae.train_utils.windows import canonicalize

WINDOW = 64


def generate_rung(checkpoint: str, data_path: str, body_path: str, per_action: int = 16, seed: int = 0) -> dict:
    """Rung (c) in brief: -> {action: {limb or steps_per_s: generated / real}, "skating": ...}."""
    from umcvae.evaluate.dynamics import dynamics, ratios_to_real
    from umcvae.model import model_from_checkpoint
    from umcvae.motion_joints import JointsFromPoses
    torch.set_num_threads(1)
    model, _ = model_from_checkpoint(checkpoint)
    d = np.load(data_path, allow_pickle=False)
    names = [str(n) for n in d["action_names"]]
    rng = np.random.default_rng(seed)
    idx = np.concatenate([rng.choice(np.where((d["split"] == 0) & (d["action"] == a))[0], per_action)
                          for a in range(len(names))])
    frames = torch.from_numpy(d["frames"])
    off = (rng.random(len(idx)) * np.maximum(d["clip_length"][idx] - WINDOW + 1, 1)).astype(np.int64)
    t = np.minimum(off[:, None] + np.arange(WINDOW), d["clip_length"][idx][:, None] - 1)
    x = canonicalize(frames[torch.from_numpy(d["clip_start"][idx][:, None] + t)])
    a = torch.from_numpy(d["action"][idx]).long()
    with torch.no_grad():
        gamma, beta = model.modulation(x, a)
        paths = {"prior": model.generate(gamma, beta, WINDOW, torch.Generator().manual_seed(seed)),
                 "recon": model(x, a)["recon"]}
    joints = JointsFromPoses(body_path)
    real = dynamics(joints(x.numpy()), a.numpy(), names)
    rounded = lambda r: {m: round(v, 3) for m, v in r.items()} if isinstance(r, dict) else round(r, 3)  # noqa: E731
    return {path: {k: rounded(r) for k, r in ratios_to_real(dynamics(joints(m.numpy()), a.numpy(), names), real).items()}
            for path, m in paths.items()}
