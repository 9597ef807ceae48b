"""Left/right mirroring: involution, FK consistency, 6D shortcut, label table."""
import numpy as np
from scipy.spatial.transform import Rotation

from umcvae.data.bvh import forward_kinematics
from umcvae.data.mirror import (mirror_action_table, mirror_frames, mirror_rotations,
                                mirror_window)
from umcvae.data.retarget import pack_frames, unpack_frames
from umcvae.data.target_body import DEFAULT_REST_JOINTS
from umcvae.skeleton import NUM_JOINTS, SMPL_JOINTS, SMPL_MIRROR, SMPL_PARENTS

M = np.diag([-1.0, 1.0, 1.0])


def random_frames(t=7, seed=1):
    rng = np.random.default_rng(seed)
    rot = Rotation.random(t * NUM_JOINTS, random_state=seed).as_matrix().reshape(t, NUM_JOINTS, 3, 3)
    return pack_frames(rot, rng.normal(size=(t, 3)))


def symmetric_rest():
    """DEFAULT_REST_JOINTS made exactly left/right symmetric (the mirror needs a symmetric rest)."""
    r = DEFAULT_REST_JOINTS
    return (r + r[list(SMPL_MIRROR)] @ M) / 2


def fk(frames, rest):
    rot, trans = unpack_frames(frames)
    offsets = rest - rest[[max(p, 0) for p in SMPL_PARENTS]]
    t = np.broadcast_to(offsets, (len(frames), NUM_JOINTS, 3)).copy()
    t[:, 0] = trans
    return forward_kinematics(SMPL_PARENTS, rot, t)[1]


def test_mirror_twice_is_identity():
    f = random_frames()
    np.testing.assert_array_equal(mirror_frames(mirror_frames(f)), f)
    rot, _ = unpack_frames(f)
    np.testing.assert_allclose(mirror_rotations(mirror_rotations(rot)), rot, atol=1e-12)


def test_fk_of_mirrored_pose_is_mirrored_fk():
    f = random_frames()
    rest = symmetric_rest()
    pos = fk(f, rest)
    pos_m = fk(mirror_frames(f), rest)
    want = (pos @ M)[:, list(SMPL_MIRROR)]  # mirror x, then swap left and right joints
    np.testing.assert_allclose(pos_m, want, atol=1e-5)


def test_6d_shortcut_matches_matrix_mirror():
    f = random_frames()
    rot, trans = unpack_frames(f)
    via_matrix = pack_frames(mirror_rotations(rot), trans * [-1, 1, 1])
    np.testing.assert_allclose(mirror_frames(f), via_matrix, atol=1e-6)
    # Mirrored rotations stay proper rotations.
    r = unpack_frames(mirror_frames(f))[0]
    np.testing.assert_allclose(np.linalg.det(r), 1.0, atol=1e-5)


def test_torch_batches():
    import torch
    f = random_frames()
    t = torch.from_numpy(np.stack([f, f]))
    out = mirror_frames(t)
    assert isinstance(out, torch.Tensor) and out.dtype == torch.float32
    np.testing.assert_array_equal(out[1].numpy(), mirror_frames(f))


def test_joint_swap_and_labels():
    assert SMPL_JOINTS[SMPL_MIRROR[SMPL_JOINTS.index("left_wrist")]] == "right_wrist"
    names = ["walk", "walk-turn-left", "walk-turn-right", "wave-left-hand", "wave-right-hand",
             "raise-up-left-hand", "raise-up-right-hand", "walk-left", "walk-right", "bow"]
    table = mirror_action_table(names)
    got = {names[i]: names[j] for i, j in enumerate(table)}
    assert got["walk"] == "walk" and got["bow"] == "bow"
    assert got["walk-turn-left"] == "walk-turn-right" and got["wave-right-hand"] == "wave-left-hand"
    assert got["raise-up-left-hand"] == "raise-up-right-hand" and got["walk-right"] == "walk-left"
    np.testing.assert_array_equal(table[table], np.arange(len(names)))
    frames, a = mirror_window(random_frames(), names.index("wave-left-hand"), table)
    assert names[a] == "wave-right-hand" and frames.shape == (7, 147)
