"""An action classifier on the latent mean, played against the action-agnostic encoder.

The paper asks the AAGE for a z "with little action information" and relies on instance norm for
it; measured on an early checkpoint, z still carried the action and the decoder read it from there, so
generations from a prior z followed the label only half of the time. This module makes the
requirement explicit: a small MLP learns to tell the action from mu (its own loss, on mu detached),
and the encoder is trained to leave it guessing (cross-entropy of its prediction to the uniform
distribution, with the classifier's weights detached). Training only: it is not in the release.
"""
from __future__ import annotations

import math

import torch
import torch.nn as nn
import torch.nn.functional as F


class LatentActionAdversary(nn.Module):
    def __init__(self, latent_dim: int, num_actions: int, hidden: int = 128):
        super().__init__()
        self.hidden = nn.Linear(latent_dim, hidden)
        self.out = nn.Linear(hidden, num_actions)
        self.num_actions = num_actions

    def logits(self, mu: torch.Tensor, frozen: bool = False) -> torch.Tensor:
        """mu [B, D] -> [B, num_actions]; frozen: the weights take no gradient (the encoder's turn)."""
        w = [(p.detach() if frozen else p) for p in (self.hidden.weight, self.hidden.bias, self.out.weight, self.out.bias)]
        return F.linear(F.relu(F.linear(mu, w[0], w[1])), w[2], w[3])

    def losses(self, mu: torch.Tensor, action: torch.Tensor) -> dict:
        """-> {"adversary": its classification loss (reaches only its weights),
               "agnostic": the encoder's confusion loss minus log K (0 when it cannot tell),
               "adversary_acc": how often it can tell}."""
        logits = self.logits(mu.detach())
        confusion = -F.log_softmax(self.logits(mu, frozen=True), dim=1).mean(dim=1).mean()
        return {"adversary": F.cross_entropy(logits, action),
                "agnostic": confusion - math.log(self.num_actions),
                "adversary_acc": (logits.argmax(1) == action).float().mean()}
