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
    assert model_config_of({"config": {"model": {**cfg, "time_input": True}}}) == ModelConfig()
    with pytest.raises(ValueError, match="time_input"):  # a decoder with no time input
        model_config_of({"config": {"model": {**cfg, "time_input": False}}})


def test_the_retired_time_encoding_pair_is_read_as_the_paper_s_sinusoid():
    """Checkpoints of the retired option pair carry time_encoding_period 64 beside time_encoding
    "sinusoid" (the period unused): read as the paper's encoding, not as today's periodic one."""
    from umcvae.model import model_config_of
    cfg = ModelConfig().to_dict()
    old = {**cfg, "time_encoding": "sinusoid", "time_encoding_period": 64}
    assert model_config_of({"config": {"model": old}}) == ModelConfig()
    with pytest.raises(ValueError, match="time_encoding"):
        model_config_of({"config": {"model": {**old, "time_encoding": "periodic"}}})
    assert model_config_of({"config": {"model": {**cfg, "time_encoding_period": 128}}}).time_encoding_period == 128
