"""umcvae.evaluate.compliance: the swap partners and the four decoding paths."""
import numpy as np
import pytest
import torch

from umcvae.evaluate.compliance import decode_paths, swap_partners
from umcvae.model import ModelConfig, UMCVAE

torch.set_num_threads(1)


def test_swap_partners_always_pick_another_action():
    actions = np.array([0, 0, 1, 2, 2, 2, 1])
    partner = swap_partners(actions, np.random.default_rng(0))
    assert (actions[partner] != actions).all()
    with pytest.raises(ValueError, match="two actions"):
        swap_partners(np.array([3, 3]), np.random.default_rng(0))


def test_decode_paths_differ_only_where_z_differs():
    torch.manual_seed(0)
    model = UMCVAE(ModelConfig(num_actions=3, aawe_node_channels=(6, 8, 6), gagcn_gating_hidden=16,
                               aawe_temporal_channels=32)).eval()
    x = torch.randn(5, 64, 147)
    a = torch.tensor([0, 1, 2, 0, 1])
    partner = torch.tensor([1, 2, 0, 1, 2])
    out = decode_paths(model, x, a, partner, torch.Generator().manual_seed(0), batch=2)
    assert set(out) == {"recon", "prior", "zero", "swap"}
    assert all(m.shape == (5, 64, 147) for m in out.values())
    with torch.no_grad():
        mu, _ = model.encode(x, a)
        g, b = model.modulation(x, a)
        recon = model.decoder(mu, g, b, torch.tensor([64]))
        swap = model.decoder(mu[partner], g, b, torch.tensor([64]))
    assert np.allclose(out["recon"], recon.numpy(), atol=1e-5)
    assert np.allclose(out["swap"], swap.numpy(), atol=1e-5)
    assert not np.allclose(out["prior"], out["zero"])
