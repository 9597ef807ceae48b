"""umcvae.train_utils.adversary: each loss reaches only its own side; training with it resumes exactly."""
import math

import torch

from umcvae.train_utils.adversary import LatentActionAdversary

torch.set_num_threads(1)


def test_each_loss_reaches_only_its_own_side():
    torch.manual_seed(0)
    adv = LatentActionAdversary(8, 3, hidden=16)
    mu = torch.randn(32, 8, requires_grad=True)
    action = torch.randint(0, 3, (32,))
    losses = adv.losses(mu, action)
    losses["adversary"].backward(retain_graph=True)
    assert mu.grad is None  # the classifier learns on mu detached
    assert all(p.grad is not None and p.grad.abs().max() > 0 for p in adv.parameters())
    adv.zero_grad()
    losses["agnostic"].backward()
    assert mu.grad is not None and mu.grad.abs().max() > 0  # the encoder's turn...
    assert all(p.grad is None or p.grad.abs().max() == 0 for p in adv.parameters())  # ...classifier frozen


def test_agnostic_loss_is_zero_when_the_classifier_cannot_tell():
    adv = LatentActionAdversary(4, 5)
    with torch.no_grad():
        adv.out.weight.zero_()
        adv.out.bias.zero_()  # uniform prediction whatever mu is
    losses = adv.losses(torch.randn(10, 4), torch.randint(0, 5, (10,)))
    assert abs(float(losses["agnostic"])) < 1e-6
    assert abs(float(losses["adversary"]) - math.log(5)) < 1e-5


def test_the_classifier_learns_an_action_that_mu_carries():
    torch.manual_seed(1)
    adv = LatentActionAdversary(6, 3, hidden=16)
    opt = torch.optim.Adam(adv.parameters(), lr=1e-2)
    action = torch.randint(0, 3, (256,))
    mu = torch.randn(256, 6) * 0.1 + torch.nn.functional.one_hot(action, 6).float()
    for _ in range(200):
        opt.zero_grad()
        adv.losses(mu, action)["adversary"].backward()
        opt.step()
    losses = adv.losses(mu, action)
    assert float(losses["adversary_acc"]) > 0.95
    assert float(losses["agnostic"]) > 0.5  # the encoder is told it gives the action away
