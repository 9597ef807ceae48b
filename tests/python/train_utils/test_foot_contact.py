"""train_utils.foot_contact: a planted foot that slides costs; a swing foot and a copy do not."""
import numpy as np
import pytest
import torch

from umcvae.body.asset import load_body
from umcvae.body.rotation import matrix_to_rot6d
from umcvae.skeleton import NUM_JOINTS, SMPL_JOINTS, TRANSLATION_SLICE
from umcvae.train import TrainConfig, compute_losses
from umcvae.train_utils.foot_contact import FootContactLoss

BODY = "public/models/body.glb"
Z = TRANSLATION_SLICE.start + 2  # the root's forward channel


@pytest.fixture(scope="module")
def loss():
    return FootContactLoss(load_body(BODY).joints_rest)


def standing(frames=16, batch=1):
    """The rest pose (feet on the ground) held for `frames` frames, root at the origin."""
    pose = torch.zeros(batch, frames, 147)
    pose[..., : NUM_JOINTS * 6] = matrix_to_rot6d(torch.eye(3).expand(NUM_JOINTS, 3, 3)).reshape(-1)
    return pose


def test_the_rest_pose_stands_on_its_feet(loss):
    planted = loss.planted(standing())  # [1, 15, 4]: left, right ankle; left, right foot
    assert planted[..., 2:].min().item() == 1.0  # the feet are low and still in every frame
    assert planted[..., :2].max().item() == 0.0  # the ankles stand higher than 5 cm at rest


def test_a_sliding_root_over_planted_feet_costs_its_speed_squared(loss):
    target = standing()
    slide = target.clone()
    slide[0, :, Z] = torch.arange(16) * 0.02  # 2 cm a frame: 0.4 m/s, under the 0.5 m/s of "still"
    assert loss(slide, target).item() == pytest.approx(4.0, rel=1e-4)  # (2 cm)^2 on each planted foot
    assert loss(target, target).item() == 0.0
    moved = target.clone()
    moved[..., TRANSLATION_SLICE] += torch.tensor([0.5, 0.0, 0.3])  # the whole clip elsewhere: no step
    assert loss(moved, target).item() < 1e-6


def test_feet_that_move_in_the_target_are_not_scored(loss):
    """A target that glides at 1 m/s has no planted foot: the recon may do what it likes with the feet."""
    target = standing()
    target[0, :, Z] = torch.arange(16) * 0.05
    assert loss.planted(target).sum().item() == 0
    assert loss(standing(), target).item() == 0.0
    lifted = standing()
    lifted[0, :, TRANSLATION_SLICE.start + 1] = 0.2  # 20 cm in the air: not on the ground either
    assert loss.planted(lifted).sum().item() == 0


def test_rows_share_one_mean_over_the_batch(loss):
    target = standing(batch=2)
    slide = target.clone()
    slide[0, :, Z] = torch.arange(16) * 0.02
    per_row = loss(slide, target)
    assert per_row.shape == (2,) and per_row[1].item() == 0.0
    assert per_row.sum().item() == pytest.approx(2.0, rel=1e-4)  # half the planted foot-frames slide


def test_shapes_and_a_missing_body_are_errors(loss):
    with pytest.raises(ValueError, match=r"\[B, T >= 2, 147\]"):
        loss(torch.zeros(1, 8, 147), torch.zeros(1, 9, 147))
    with pytest.raises(ValueError, match="rest joints"):
        FootContactLoss(np.zeros((3, 3)))
    with pytest.raises(ValueError, match="needs train.body"):
        TrainConfig(lambda_foot_contact=1e-3, body=None)


def test_compute_losses_adds_it_on_the_rows_under_pose_l2(loss):
    motion = standing(batch=2)
    recon = motion.clone()
    recon[:, :, Z] = torch.arange(16) * 0.02
    out = {"recon": recon, "mu": torch.zeros(2, 4), "logvar": torch.zeros(2, 4), "from_prior": None}
    off = compute_losses(out, motion, TrainConfig(lambda_kl=0.0), foot_contact=loss)
    on = compute_losses(out, motion, TrainConfig(lambda_kl=0.0, lambda_foot_contact=1e-3), foot_contact=loss)
    assert "foot_contact" not in off
    assert on["foot_contact"].item() == pytest.approx(4.0, rel=1e-4)
    assert on["total"].item() == pytest.approx(off["total"].item() + 4e-3, rel=1e-4)
    # a window decoded from a prior z gets the spectrum loss instead: only row 0 is scored
    recon[1, :, Z] = torch.arange(16) * 0.01
    prior = compute_losses({**out, "from_prior": torch.tensor([False, True])}, motion,
                           TrainConfig(lambda_kl=0.0, lambda_foot_contact=1e-3, prior_loss="spectrum"), foot_contact=loss)
    assert prior["foot_contact"].item() == pytest.approx(4.0, rel=1e-4)
    assert SMPL_JOINTS.index("left_foot") > 0


def test_the_gradient_moves_the_root_not_the_legs(loss):
    """Where a planted foot slides, the loss asks the root to follow it: the rotations get no gradient."""
    target = standing()
    recon = target.clone()
    recon[0, :, Z] = torch.arange(16) * 0.02
    recon.requires_grad_(True)
    loss(recon, target).sum().backward()
    assert recon.grad[..., : NUM_JOINTS * 6].abs().max().item() == 0.0
    assert recon.grad[..., TRANSLATION_SLICE].abs().max().item() > 0.0
