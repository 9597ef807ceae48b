"""The foot-contact loss (train.lambda_foot_contact): a foot that is planted in the target stays put.

Where the target's foot is on the ground and still (below the skating measure's 5 cm in two adjacent
frames and slower than its 0.5 m/s: umcvae.evaluate.dynamics), the reconstruction's same foot is
asked not to move horizontally (the ankles too, in the frames where they are that low): the squared world-space step of that foot in cm per frame, summed
over the target's planted foot-frames and divided by their number in the batch. Pose L2 on the
channels does not tie the root's travel to the stance foot: reconstructions kept the walk's root
speed while the planted foot slid at 0.86 m/s (real: 0.06; docs/experiments.md, "Skating feet").

The gradient reaches the root translation only: the legs are left to pose L2, and the root is asked
to travel as the reconstruction's own stance foot pushes it. With the rotations in the gradient as
well, the cheapest way to keep a foot put was to swing the legs less (locomotion ankles 0.81 -> 0.42
of real within 300 steps at weight 3e-3; 0.3 in a whole run at 1e-3).
"""
from __future__ import annotations

import numpy as np
import torch

from umcvae.body.lbs import forward_kinematics, pose147_to_rotmats
from umcvae.evaluate.dynamics import FPS, SKATE_HEIGHT_M, SKATE_SPEED_MS
from umcvae.skeleton import NUM_JOINTS, SMPL_JOINTS, SMPL_PARENTS

FEET = [SMPL_JOINTS.index(n) for n in ("left_ankle", "right_ankle", "left_foot", "right_foot")]


class FootContactLoss(torch.nn.Module):
    """(recon, motion) [B, T, 147] -> [B]: each row's share of the batch's mean squared horizontal
    step (cm/frame) of recon's feet over the foot-frames where motion's foot is planted."""

    def __init__(self, joints_rest: np.ndarray):
        super().__init__()
        rest = torch.as_tensor(np.asarray(joints_rest, dtype=np.float32))
        if rest.shape != (NUM_JOINTS, 3):
            raise ValueError(f"expected rest joints [{NUM_JOINTS}, 3], got {tuple(rest.shape)}")
        self.register_buffer("rest", rest)

    def feet(self, pose: torch.Tensor, root_only: bool = False) -> torch.Tensor:
        """pose [B, T, 147] -> world positions of the ankles and feet [B, T, 4, 3] in metres;
        root_only: the gradient reaches the root translation only (the rotations are detached)."""
        b, t, c = pose.shape
        rot, trans = pose147_to_rotmats(pose.reshape(b * t, c))
        if root_only:
            rot = rot.detach()
        _, joints = forward_kinematics(rot, self.rest.expand(b * t, -1, -1), SMPL_PARENTS)
        return (joints[:, FEET] + trans[:, None]).reshape(b, t, len(FEET), 3)

    def planted(self, motion: torch.Tensor) -> torch.Tensor:
        """[B, T, 147] -> [B, T - 1, 4] float: 1 where the foot is low in both frames and still."""
        with torch.no_grad():
            feet = self.feet(motion)
            low = feet[..., 1] < SKATE_HEIGHT_M
            still = torch.diff(feet[..., [0, 2]], dim=1).norm(dim=-1) * FPS < SKATE_SPEED_MS
            return (low[:, 1:] & low[:, :-1] & still).float()

    def forward(self, recon: torch.Tensor, motion: torch.Tensor) -> torch.Tensor:
        if recon.shape != motion.shape or recon.dim() != 3 or recon.shape[1] < 2:
            raise ValueError(f"expected two [B, T >= 2, 147] tensors of one shape, got {tuple(recon.shape)} and {tuple(motion.shape)}")
        planted = self.planted(motion)
        step = torch.diff(self.feet(recon, root_only=True)[..., [0, 2]], dim=1)
        cost = (step * 100).pow(2).sum(-1) * planted
        return cost.sum((1, 2)) / planted.sum().clamp(min=1)
