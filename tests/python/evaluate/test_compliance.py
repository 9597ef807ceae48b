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


def test_the_table_shows_steps_and_the_compliance_decomposition():
    from umcvae.evaluate.table import markdown_table
    cell = {"mean": 0.5, "ci95": 0.01}
    result = {"recognizer": {"acc_real_test": 0.98}, "protocol": {"repetitions": 20, "length_frames": 64},
              "rows": [{"name": "umcvae", "train_minutes": 124.2, "train_steps": 10441,
                        **{k: cell for k in ("fid_tr", "fid_te", "acc", "div", "mm")}}],
              "missing_rows": ["wo_lr"],
              "compliance": [{"checkpoint": "a.pt", "steps": 6553, "acc_recon": 0.6773, "acc_prior": 0.5842,
                              "acc_zero": 0.5972, "acc_swap": 0.5804, "acc_swap_vs_z_source": 0.0698}]}
    text = markdown_table(result)
    assert "| UM-CVAE (shipped model: ONNX decoder + FiLM bank) | 124 | 10,441 | 0.500 ± 0.010 |" in text
    assert "| shipped switches w/o LR, equal budget | not trained yet | | | | | | |" in text
    assert "| a.pt | 6,553 | 67.7 | 58.4 | 59.7 | 58.0 | 7.0 |" in text
