"""umcvae.rows: the equal-budget rows as model folders (their sources, w/o FiLM's bank)."""
import numpy as np
import pytest
import torch

from umcvae.model import UMCVAE
from umcvae.model.config import ModelConfig
from umcvae.rows import action_bias_bank, prepare_sub_folder, row_sources

torch.set_num_threads(1)


def test_an_unknown_row_names_the_rows():
    with pytest.raises(ValueError, match="the rows are umcvae_equal_budget"):
        row_sources("wo_everything")


def test_a_missing_checkpoint_names_the_training_command(tmp_path):
    with pytest.raises(FileNotFoundError, match="scripts/train-ablations.sh wo_in"):
        row_sources("wo_in", str(tmp_path))


def test_a_row_without_a_bank_file_is_an_action_bias_row(tmp_path):
    (tmp_path / "wo_film.pt").write_bytes(b"")
    ckpt, bank = row_sources("wo_film", str(tmp_path))
    assert ckpt.endswith("wo_film.pt") and bank is None


def test_a_film_row_needs_its_bank_file():
    with pytest.raises(ValueError, match="needs its bank file"):
        action_bias_bank(UMCVAE(ModelConfig(num_actions=3)), {"action_names": ["a", "b", "c"]})


def test_the_action_bias_bank_is_gamma_one_and_the_bias():
    cfg = ModelConfig(num_actions=3, modulation="bias")
    model = UMCVAE(cfg).eval()
    bank = action_bias_bank(model, {"action_names": ["a", "b", "c"]})
    d = cfg.latent_dim
    assert bank["film"].shape == (3, 2 * d)
    np.testing.assert_allclose(bank["film"][:, :d], 1.0)
    assert list(bank["action"]) == [0, 1, 2]


def test_a_sub_folder_gets_the_shipped_body(tmp_path):
    (tmp_path / "body.glb").write_bytes(b"glb")
    (tmp_path / "metrics.json").write_text("{}")
    prepare_sub_folder(str(tmp_path / "bandai18"), str(tmp_path), with_metrics=False)
    assert (tmp_path / "bandai18" / "body.glb").read_bytes() == b"glb"
    assert not (tmp_path / "bandai18" / "metrics.json").exists()
    prepare_sub_folder(str(tmp_path / "wo_in"), str(tmp_path), with_metrics=True)
    assert (tmp_path / "wo_in" / "metrics.json").exists()
