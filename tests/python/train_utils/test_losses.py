"""train_utils.losses: the frame-to-frame change term (train.lambda_velocity)."""
import math

import pytest
import torch

from umcvae.train_utils.config import TrainConfig
from umcvae.train_utils.losses import compute_losses


def swing(amplitude: float, frames: int = 64, cycles: float = 8.0) -> torch.Tensor:
    t = torch.arange(frames, dtype=torch.float32)[None, :, None]
    return amplitude * torch.sin(2 * math.pi * cycles * t / frames).expand(1, frames, 3)


def losses(recon, motion, **train):
    out = {"recon": recon, "mu": torch.zeros(len(recon), 4), "logvar": torch.zeros(len(recon), 4)}
    return compute_losses(out, motion, TrainConfig(body=None, **train))


def test_off_by_default_and_weighted_into_the_total():
    target, still = swing(0.1), torch.zeros(1, 64, 3)
    assert "velocity" not in losses(still, target)
    on = losses(still, target, lambda_velocity=2.0)
    assert on["total"].item() == pytest.approx(on["pose"].item() + 2.0 * on["velocity"].item(), rel=1e-6)


def test_it_weighs_a_fast_swing_more_than_pose_l2_does():
    """A held pose in place of a small fast swing costs pose L2 its power only; the change term
    adds about (2 sin(pi f / fs))^2 times that, more for a faster swing."""
    still = torch.zeros(1, 64, 3)
    slow, fast = losses(still, swing(0.1, cycles=2), lambda_velocity=1.0), losses(still, swing(0.1, cycles=16), lambda_velocity=1.0)
    assert slow["pose"].item() == pytest.approx(fast["pose"].item(), rel=1e-3)
    assert fast["velocity"].item() > 20 * slow["velocity"].item()
    exact = losses(swing(0.1, cycles=16), swing(0.1, cycles=16), lambda_velocity=1.0)
    assert exact["velocity"].item() < 1e-12


def test_only_the_rows_under_the_pose_loss_count():
    motion = torch.cat([swing(0.1), swing(0.1)])
    recon = torch.cat([swing(0.1), torch.zeros(1, 64, 3)])
    kw = {"lambda_velocity": 1.0, "prior_loss": "spectrum"}
    out = {"recon": recon, "mu": torch.zeros(2, 4), "logvar": torch.zeros(2, 4)}
    prior_row = compute_losses({**out, "from_prior": torch.tensor([False, True])}, motion, TrainConfig(body=None, **kw))
    assert prior_row["velocity"].item() < 1e-12  # the still row is a prior-z row: scored phase-blind instead
    with pytest.raises(ValueError, match="lambda_velocity"):
        TrainConfig(lambda_velocity=-1.0)


def test_padding_past_a_clip_is_in_no_loss():
    """Frames marked invalid (a short clip's padding) cost nothing in any term."""
    torch.manual_seed(0)
    motion = torch.randn(2, 40, 147)
    recon = motion.clone()
    recon[:, 30:] += 5.0  # wrong only on the padding
    valid = torch.ones(2, 40, dtype=torch.bool)
    valid[:, 30:] = False
    out = {"recon": recon, "mu": torch.zeros(2, 4), "logvar": torch.zeros(2, 4),
           "from_prior": torch.tensor([False, True])}
    tc = TrainConfig(body=None, lambda_velocity=4.0, prior_loss="spectrum")
    masked = compute_losses(out, motion, tc, valid=valid)
    assert float(masked["pose"]) == 0 and float(masked["velocity"]) == 0 and float(masked["prior_spectrum"]) == 0
    assert float(compute_losses(out, motion, tc)["pose"]) > 1  # unmasked, the same padding costs


def test_the_decoder_may_decode_fewer_frames_than_the_window_holds():
    motion = torch.randn(2, 64, 147)
    out = {"recon": motion[:, :40].clone(), "mu": torch.zeros(2, 4), "logvar": torch.zeros(2, 4)}
    assert float(compute_losses(out, motion, TrainConfig(body=None))["pose"]) == 0


def test_the_frames_past_the_window_are_scored_where_the_clip_goes_on():
    """train.continuation_l2: the decode's frames past the window against the clip's next frames,
    pose L2 where the clip goes on (valid), none on a prior-z row; a decode that begins again pays."""
    clip = swing(0.3, frames=80, cycles=2.5)  # 80 frames: the 64-frame window and 16 that follow
    window, going_on, begins_again = clip[:, :64], clip[:, 64:], clip[:, :16]
    out = lambda nxt: {"recon": window.clone(), "recon_next": nxt, "mu": torch.zeros(1, 4), "logvar": torch.zeros(1, 4)}  # noqa: E731
    tc = TrainConfig(body=None)
    assert float(compute_losses(out(going_on.clone()), clip, tc)["continuation"]) == 0
    restart = compute_losses(out(begins_again.clone()), clip, tc)
    assert float(restart["continuation"]) == pytest.approx(float(((begins_again - going_on) ** 2).mean()), rel=1e-5)
    assert float(restart["total"]) == pytest.approx(float(restart["pose"] + restart["continuation"]), rel=1e-5)
    ended = torch.ones(1, 80, dtype=torch.bool)
    ended[:, 64:] = False  # the clip ends with the window
    assert float(compute_losses(out(begins_again.clone()), clip, tc, valid=ended)["continuation"]) == 0
    two = {"recon": torch.cat([window, window]), "recon_next": torch.cat([going_on, begins_again]),
           "mu": torch.zeros(2, 4), "logvar": torch.zeros(2, 4), "from_prior": torch.tensor([False, True])}
    scored = compute_losses(two, torch.cat([clip, clip]), TrainConfig(body=None, prior_loss="spectrum"))
    assert float(scored["continuation"]) == 0  # the prior-z row's frames past the window: its own loss scores them


def test_the_continuation_needs_the_clip_frames_a_batch_holds():
    from umcvae.train_utils.config import Config
    with pytest.raises(ValueError, match="continuation_l2"):
        Config.from_dict({"train": {"continuation_l2": 16}})
    with pytest.raises(ValueError, match="continuation_l2"):
        Config.from_dict({"train": {"prior_decode_frames": 128, "continuation_l2": 65}})
    assert Config.from_dict({"train": {"prior_decode_frames": 128, "continuation_l2": 16}}).train.continuation_l2 == 16
