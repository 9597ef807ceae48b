"""BodyModel: the loaded body asset as torch buffers, skinning 147-channel pose frames."""
import numpy as np
import torch

from umcvae.body.asset import load_body
from umcvae.body.lbs import dense_skin_weights, skin_poses147
from umcvae.skeleton import SMPL_PARENTS

# The paper's vertex loss needs vertices, not all of them: every 8th unique vertex (~1.7k of the
# shipped body's 13.7k) keeps the loss's cost small next to the decoder's while still covering
# the whole surface (MakeHuman's vertex order runs region by region, so a stride samples every
# region in proportion to its vertex count). UV-seam copies are skipped: they would double-count.
VERTEX_SUBSET_STEP = 8


def vertex_subset(asset, step=VERTEX_SUBSET_STEP):
    """Fixed vertex indices [ceil(U/step)] int64: every `step`-th of the asset's U unique positions."""
    return torch.arange(0, asset.unique_vertex_count, step, dtype=torch.int64)


class BodyModel(torch.nn.Module):
    """Owns one BodyAsset as buffers (float32 unless `dtype` says otherwise).

    forward(pose [N,147], shape [N,S] = None, vertex_subset [V'] = None)
      -> joints [N,24,3], vertices [N,V',3] (metres, root translation added).
    """

    def __init__(self, asset, dtype=torch.float32):
        super().__init__()
        if isinstance(asset, str):
            asset = load_body(asset)
        self.asset = asset
        self.shape_names = list(asset.shape_names)
        self.parents = tuple(SMPL_PARENTS)
        f = lambda a: torch.as_tensor(np.asarray(a), dtype=dtype)  # noqa: E731
        self.register_buffer("template", f(asset.vertices))
        self.register_buffer("joints_rest", f(asset.joints_rest))
        self.register_buffer("weights", dense_skin_weights(torch.as_tensor(asset.skin_joints),
                                                           f(asset.skin_weights)))
        self.register_buffer("shape_vertex_dirs", f(asset.shape_vertex_dirs))
        self.register_buffer("shape_joint_dirs", f(asset.shape_joint_dirs))
        self.register_buffer("faces", torch.as_tensor(asset.faces, dtype=torch.int64))

    @property
    def num_shapes(self):
        return len(self.shape_names)

    def vertex_subset(self, step=VERTEX_SUBSET_STEP):
        return vertex_subset(self.asset, step).to(self.template.device)

    def forward(self, pose, shape=None, vertex_subset=None):
        if pose.ndim != 2 or pose.shape[1] != 147:
            raise ValueError(f"pose must be [N,147], got {tuple(pose.shape)}")
        if shape is not None and (shape.ndim != 2 or shape.shape != (pose.shape[0], self.num_shapes)):
            raise ValueError(f"shape must be [N,{self.num_shapes}], got {tuple(shape.shape)}")
        return skin_poses147(pose.to(self.template.dtype), self.template, self.joints_rest, self.weights,
                             self.parents, shape=None if shape is None else shape.to(self.template.dtype),
                             vertex_dirs=self.shape_vertex_dirs, joint_dirs=self.shape_joint_dirs,
                             vertex_subset=vertex_subset)
