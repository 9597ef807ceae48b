"""SMPL-style skinning as pure, batched, differentiable torch functions (mirrored in web/body/lbs.ts).

B = batch, J = 24 joints, V = vertices, S = shape blend shapes. Rest = T-pose with world-aligned
joint frames, so a joint's local rotation is relative to its parent and identity is the rest.
"""
import torch

from umcvae.body.rotation import rot6d_to_matrix
from umcvae.skeleton import NUM_JOINTS, TRANSLATION_SLICE


def blend_shapes(shape, template, shape_dirs):
    """Shape blend: template [V,3] + sum_s shape[b,s] * shape_dirs[s] -> [B,V,3].

    shape [B,S] (values in shape units, 0 = the default body); shape_dirs [S,V,3] metres per unit.
    The same function shapes the rest joints (template [24,3], dirs [S,24,3])."""
    return template.unsqueeze(0) + torch.einsum("bs,svc->bvc", shape, shape_dirs)


def forward_kinematics(rotmats, joints_rest, parents):
    """Local rotations -> global rotations and posed joint positions.

    rotmats [B,J,3,3] local rotations (joint j relative to its parent); joints_rest [B,J,3];
    parents: sequence of J ints, parents[j] < j, -1 for the root (SMPL_PARENTS).
    Returns (global_rotmats [B,J,3,3], joints [B,J,3]); the root stays at its rest position
    (add the root translation to both joints and vertices afterwards).
    """
    global_rot = [rotmats[:, 0]]
    joints = [joints_rest[:, 0]]
    for j in range(1, len(parents)):
        p = parents[j]
        global_rot.append(global_rot[p] @ rotmats[:, j])
        offset = (joints_rest[:, j] - joints_rest[:, p]).unsqueeze(-1)  # rest bone, world-aligned
        joints.append(joints[p] + (global_rot[p] @ offset).squeeze(-1))
    return torch.stack(global_rot, 1), torch.stack(joints, 1)


def dense_skin_weights(skin_joints, skin_weights, num_joints=NUM_JOINTS):
    """[V,4] joint indices + [V,4] weights -> dense [V,J] weights (duplicates add up)."""
    dense = torch.zeros(skin_joints.shape[0], num_joints, dtype=skin_weights.dtype, device=skin_weights.device)
    return dense.scatter_add_(1, skin_joints.long(), skin_weights)


def linear_blend_skinning(vertices_rest, weights, global_rot, joints, joints_rest):
    """v' = sum_j w_j (R_j (v - Jrest_j) + J_j).

    vertices_rest [B,V,3]; weights [V,J] dense (rows sum to 1); global_rot [B,J,3,3];
    joints [B,J,3] posed; joints_rest [B,J,3]. Returns [B,V,3].
    Blends the 3x4 joint transforms first (one [V,J] x [J,12] product per item) rather than
    gathering per-vertex matrices, which keeps memory at B*V*12.
    """
    t = joints - (global_rot @ joints_rest.unsqueeze(-1)).squeeze(-1)  # [B,J,3]
    transforms = torch.cat((global_rot, t.unsqueeze(-1)), dim=-1)  # [B,J,3,4]
    b, j = transforms.shape[:2]
    blended = (weights @ transforms.reshape(b, j, 12)).reshape(b, -1, 3, 4)  # [B,V,3,4]
    return (blended[..., :3] @ vertices_rest.unsqueeze(-1)).squeeze(-1) + blended[..., 3]


def pose147_to_rotmats(pose):
    """[N,147] pose frames (umcvae.skeleton layout) -> (local rotmats [N,24,3,3], translation [N,3])."""
    rot6d = pose[:, :NUM_JOINTS * 6].reshape(-1, NUM_JOINTS, 6)
    return rot6d_to_matrix(rot6d), pose[:, TRANSLATION_SLICE]


def skin_poses147(pose, template, joints_rest, weights, parents, shape=None, vertex_dirs=None,
                  joint_dirs=None, vertex_subset=None):
    """Frames -> (joints [N,24,3], vertices [N,V',3]) in metres, root translation added to both.

    pose [N,147]; template [V,3]; joints_rest [24,3]; weights [V,24] dense; parents (SMPL_PARENTS);
    shape [N,S] or None with vertex_dirs [S,V,3] and joint_dirs [S,24,3]; vertex_subset: index
    tensor [V'] (skins only those vertices; joints are always all 24).
    The translation's Y is relative to the rest pelvis height, so adding it to the rest pelvis
    (which already stands at that height) is exactly the convention of the pose layout.
    """
    n = pose.shape[0]
    rotmats, translation = pose147_to_rotmats(pose)
    if vertex_subset is not None:
        template, weights = template[vertex_subset], weights[vertex_subset]
        vertex_dirs = vertex_dirs[:, vertex_subset] if vertex_dirs is not None else None
    if shape is not None:
        vertices_rest = blend_shapes(shape, template, vertex_dirs)
        joints_rest_b = blend_shapes(shape, joints_rest, joint_dirs)
    else:
        vertices_rest = template.unsqueeze(0).expand(n, -1, -1)
        joints_rest_b = joints_rest.unsqueeze(0).expand(n, -1, -1)
    global_rot, joints = forward_kinematics(rotmats, joints_rest_b, parents)
    vertices = linear_blend_skinning(vertices_rest, weights, global_rot, joints, joints_rest_b)
    offset = translation.unsqueeze(1)
    return joints + offset, vertices + offset
