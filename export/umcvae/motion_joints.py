"""Joint positions of pose sequences on the shipped body's rest skeleton (evaluation, export checks)."""
import numpy as np
import torch

from umcvae.body.asset import load_body
from umcvae.body.lbs import forward_kinematics, pose147_to_rotmats
from umcvae.skeleton import NUM_JOINTS, SMPL_PARENTS


class JointsFromPoses:
    """poses [..., T, 147] -> joints [..., T, 24, 3] in metres, root translation added."""

    def __init__(self, body_path: str, chunk_frames: int = 65536):
        self.rest_joints = np.asarray(load_body(body_path).joints_rest, dtype=np.float32)
        self._rest = torch.from_numpy(self.rest_joints)
        self.chunk = chunk_frames

    @torch.no_grad()
    def __call__(self, poses: np.ndarray) -> np.ndarray:
        poses = np.asarray(poses, dtype=np.float32)
        flat = torch.from_numpy(poses.reshape(-1, poses.shape[-1]))
        out = []
        # 3x3 products are too small to split across threads: one thread is 5-7x faster here.
        threads = torch.get_num_threads()
        torch.set_num_threads(1)
        try:
            for i in range(0, len(flat), self.chunk):
                rot, trans = pose147_to_rotmats(flat[i:i + self.chunk])
                _, joints = forward_kinematics(rot, self._rest.expand(len(rot), -1, -1), SMPL_PARENTS)
                out.append((joints + trans[:, None, :]).numpy())
        finally:
            torch.set_num_threads(threads)
        return np.concatenate(out).reshape(*poses.shape[:-1], NUM_JOINTS, 3)
