"""The training loss (paper 3.2): L = l_pr * L_pr + l_vr * L_vr + l_kl * L_kl, with the prior-z
windows' phase-blind loss of train_utils.prior_loss."""
from __future__ import annotations

import torch

from umcvae.train_utils.config import TrainConfig


def kl_divergence(mu: torch.Tensor, logvar: torch.Tensor) -> torch.Tensor:
    """KL(q(z|X) || N(0, I)) summed over latent dims, mean over the batch."""
    return (-0.5 * (1 + logvar - mu.pow(2) - logvar.exp()).sum(dim=1)).mean()


def frame_change(x: torch.Tensor) -> torch.Tensor:
    """[B, T, C] -> [B, T - 1, C]: each frame's change from the one before."""
    return x[:, 1:] - x[:, :-1]


def continued_spectrum(long: torch.Tensor, target: torch.Tensor, valid: torch.Tensor | None,
                       window: int, stride: int = 0, velocity: float = 0.0) -> torch.Tensor:
    """train.prior_decode_frames: long decodes [B, N, C] and their clips' frames [B, N, C] (valid
    [B, N]: inside the clip) -> [B]: the prior-z loss of each `window` frames starting every
    `stride` frames (0: back to back), averaged over those that reach into the clip; padding counts
    as reconstructed exactly. velocity > 0: plus that weight times the same loss of the frame-to-frame
    change, in the windows wholly inside the clip (a jump between two frames is a spike there, spread
    over every frequency, where in the pose it is a step that the motion's own low frequencies hide)."""
    from umcvae.train_utils.prior_loss import shift_invariant_loss
    starts = range(0, long.shape[1] - window + 1, stride or window)
    if valid is None:
        valid = torch.ones(long.shape[:2], dtype=torch.bool)
    long = torch.where(valid[..., None], long, target)
    parts = torch.stack([shift_invariant_loss(long[:, k:k + window], target[:, k:k + window]) for k in starts])
    if velocity > 0:
        whole = torch.stack([valid[:, k:k + window].all(1) for k in starts]).to(parts.dtype)
        parts = parts + velocity * whole * torch.stack(
            [shift_invariant_loss(frame_change(long[:, k:k + window]), frame_change(target[:, k:k + window])) for k in starts])
    inside = torch.stack([valid[:, k:k + window].any(1) for k in starts]).to(parts.dtype)
    return (parts * inside).sum(0) / inside.sum(0).clamp(min=1)


def compute_losses(out: dict, motion: torch.Tensor, tc: TrainConfig, vertex_body=None,
                   valid: torch.Tensor | None = None) -> dict:
    """Pose L2 on the 147 channels (and, with tc.lambda_velocity, on their frame-to-frame change),
    vertex L2 through the body's skinning, KL; mean squared errors
    as in ACTOR (the paper's 1/T sum of norms, squared and averaged over channels). With
    tc.prior_loss "spectrum", the windows decoded from a prior z (out["from_prior"]) get
    train_utils.prior_loss instead of pose and vertex L2 ("prior_spectrum"). valid [B, T] (bool):
    the frames inside their clips; the others (padding) count as reconstructed exactly. With
    out["recon_next"] (train.continuation_l2): pose L2 on the encoder-z windows' frames past the
    window against the clip's next frames, where it goes on ("continuation")."""
    recon = out["recon"]
    full, full_valid = motion, valid  # with train.prior_decode_frames: the window and its clip's next frames
    motion = motion[:, :recon.shape[1]]
    if valid is not None:  # padding past a clip's end: the target itself, no loss
        valid = valid[:, :recon.shape[1]]
        recon = torch.where(valid[..., None], recon, motion)
    row_pose = ((recon - motion) ** 2).mean((1, 2))
    keep = None  # rows under the pose loss and vertex L2 (None: all)
    if tc.prior_loss == "spectrum" and out.get("from_prior") is not None and bool(out["from_prior"].any()):
        from umcvae.train_utils.prior_loss import shift_invariant_loss
        prior = out["from_prior"]
        keep = ~prior
        if out.get("prior_recon") is None:
            spectrum = shift_invariant_loss(recon[prior], motion[prior]).sum() / len(prior)
        else:  # each window's length of the long decode against its clip's own frames, then the mean
            spectrum = continued_spectrum(out["prior_recon"], full[prior], None if full_valid is None else full_valid[prior],
                                          recon.shape[1], tc.prior_score_stride,
                                          tc.lambda_velocity if tc.prior_velocity else 0.0).sum() / len(prior)
    if keep is None:
        pose = row_pose.mean()
    else:
        pose = row_pose[keep].sum() / len(keep)
        recon, motion = recon[keep], motion[keep]
    losses = {"pose": pose, "kl": kl_divergence(out["mu"], out["logvar"])}
    total = tc.lambda_pose * losses["pose"] + tc.lambda_kl * losses["kl"]
    if tc.lambda_velocity > 0 and len(motion) and motion.shape[1] > 1:
        losses["velocity"] = ((frame_change(recon) - frame_change(motion)) ** 2).mean((1, 2)).sum() / len(row_pose)
        total = total + tc.lambda_velocity * losses["velocity"]
    if out.get("recon_next") is not None:  # train.continuation_l2: the frames past the window, where the clip goes on
        after = slice(recon.shape[1], recon.shape[1] + out["recon_next"].shape[1])
        going_on = torch.ones_like(out["recon_next"][..., 0], dtype=torch.bool) if full_valid is None else full_valid[:, after]
        if keep is not None:
            going_on = going_on & keep[:, None]
        err = ((out["recon_next"] - full[:, after]) ** 2).mean(2)
        losses["continuation"] = (err * going_on).sum() / going_on.sum().clamp(min=1)
        total = total + tc.lambda_pose * losses["continuation"]
    if keep is not None:
        losses["prior_spectrum"] = spectrum
        total = total + tc.lambda_pose * spectrum
    if vertex_body is not None and tc.lambda_vertex > 0 and len(motion):
        if 0 < tc.vertex_frames < motion.shape[1]:
            # Skinning every frame costs more than the rest of the step on 2 cores (measured
            # 0.66 s of LBS for 32 x 64 frames); a random subset of frames per window is an
            # unbiased estimate of the same mean at 1/8 of the cost.
            frames = torch.rand(motion.shape[:2]).argsort(dim=1)[:, : tc.vertex_frames]
            pick = lambda x: torch.gather(x, 1, frames[..., None].expand(-1, -1, x.shape[-1]))  # noqa: E731
            motion, recon = pick(motion), pick(recon)
        with torch.no_grad():
            target = vertex_body(motion)
        losses["vertex"] = torch.mean((vertex_body(recon) - target) ** 2)
        if keep is not None:
            losses["vertex"] = losses["vertex"] * len(motion) / len(keep)
        total = total + tc.lambda_vertex * losses["vertex"]
    losses["total"] = total
    return losses
