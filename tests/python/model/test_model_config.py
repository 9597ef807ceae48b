"""umcvae.model.config: unknown keys, bad values, retired options."""
import pytest
import torch

from umcvae.model import ModelConfig

torch.set_num_threads(1)


def test_config_rejects_unknown_keys_and_bad_values():
    with pytest.raises(ValueError, match="unknown model config key"):
        ModelConfig.from_dict({"latent_dims": 128})
    with pytest.raises(ValueError, match="modulation"):
        ModelConfig(modulation="concat")
    with pytest.raises(ValueError, match="6 temporal conv"):
        ModelConfig(aage_kernels=(15, 15, 7))
    with pytest.raises(ValueError, match="decoder_hidden"):
        ModelConfig(decoder_hidden=128)
    cfg = ModelConfig.from_dict(ModelConfig(latent_dim=256).to_dict())
    assert cfg == ModelConfig()


def test_a_retired_option_is_read_at_its_no_op_value_and_refused_otherwise():
    from umcvae.model import model_config_of
    cfg = ModelConfig().to_dict()
    assert model_config_of({"config": {"model": {**cfg, "latent_time_modulation": False}}}) == ModelConfig()
    with pytest.raises(ValueError, match="latent_time_modulation"):
        model_config_of({"config": {"model": {**cfg, "latent_time_modulation": True}}})
