"""A run's release, and the decoder-only release an evaluation row keeps (umcvae.train_utils.run_state)."""
import os

import pytest
import torch

from umcvae.io_utils import atomic_torch_save
from umcvae.model import ModelConfig, UMCVAE, model_from_checkpoint
from umcvae.train_utils.run_state import write_release


def _release(tmp_path, cfg: ModelConfig) -> str:
    torch.manual_seed(0)
    model = UMCVAE(cfg)
    path = str(tmp_path / "full.pt")
    atomic_torch_save({"config": {"model": cfg.to_dict()}, "model": model.state_dict(), "steps": 3,
                       "phases": [{"name": "t", "steps": 3, "minutes": 0.1}]}, path)
    return path


@pytest.mark.parametrize("modulation", ["film", "bias"])
def test_a_decoder_only_release_decodes_exactly_as_the_full_one_and_is_smaller(tmp_path, modulation):
    full = _release(tmp_path, ModelConfig(num_actions=4, modulation=modulation))
    write_release(full, str(tmp_path / "f16.pt"))
    write_release(full, str(tmp_path / "dec.pt"), decoder=True)
    a, _ = model_from_checkpoint(str(tmp_path / "f16.pt"))
    b, ckpt = model_from_checkpoint(str(tmp_path / "dec.pt"))
    assert os.path.getsize(tmp_path / "dec.pt") < 0.6 * os.path.getsize(tmp_path / "f16.pt")
    assert "decoder" in ckpt["parts"] and "action_agnostic_encoder" not in ckpt["parts"]
    g = torch.Generator().manual_seed(1)
    gamma, beta = a.modulation(None, torch.tensor([0, 3])) if modulation == "bias" else \
        (1 + 0.1 * torch.randn(2, a.cfg.latent_dim, generator=g), 0.1 * torch.randn(2, a.cfg.latent_dim, generator=g))
    if modulation == "bias":  # the bias ablation's "bank" is kept with the decoder
        assert all(torch.equal(x, y) for x, y in zip((gamma, beta), b.modulation(None, torch.tensor([0, 3]))))
    out_a = a.generate(gamma, beta, 40, torch.Generator().manual_seed(2))
    out_b = b.generate(gamma, beta, 40, torch.Generator().manual_seed(2))
    assert torch.equal(out_a, out_b)


def test_encoding_with_a_decoder_only_release_says_what_is_missing(tmp_path):
    full = _release(tmp_path, ModelConfig(num_actions=4))
    write_release(full, str(tmp_path / "dec.pt"), decoder=True)
    model, _ = model_from_checkpoint(str(tmp_path / "dec.pt"))
    with pytest.raises(ValueError, match="decoder-only release .* no action_agnostic_encoder"):
        model.encode(torch.zeros(1, 64, 147), torch.tensor([0]))
    with pytest.raises(ValueError, match="no action_aware_encoder"):
        model.modulation(torch.zeros(1, 64, 147), torch.tensor([0]))


def test_a_release_whose_parts_do_not_fit_the_model_names_the_file(tmp_path):
    full = _release(tmp_path, ModelConfig(num_actions=4))
    write_release(full, str(tmp_path / "dec.pt"), decoder=True)
    rel = torch.load(str(tmp_path / "dec.pt"), weights_only=True)
    rel["model"] = {k: v for k, v in rel["model"].items() if not k.startswith("decoder.to_pose")}
    atomic_torch_save(rel, str(tmp_path / "broken.pt"))
    with pytest.raises(Exception, match="broken.pt.*does not fit the model"):
        model_from_checkpoint(str(tmp_path / "broken.pt"))
