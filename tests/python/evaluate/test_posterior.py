"""umcvae.evaluate.posterior: the codes of training windows against the prior."""
import numpy as np
import pytest
import torch

from umcvae.evaluate.posterior import posterior_spread
from umcvae.model import ModelConfig, UMCVAE
from umcvae.train_utils.data import load_clips
from umcvae.train_utils.synthetic import make_synthetic_dataset

torch.set_num_threads(1)


@pytest.fixture(scope="module")
def setup(tmp_path_factory):
    path = str(tmp_path_factory.mktemp("posterior") / "synthetic.npz")
    make_synthetic_dataset(path, clips_per_action=4)
    torch.manual_seed(0)
    model = UMCVAE(ModelConfig(num_actions=3, aawe_node_channels=(6, 8, 6), gagcn_gating_hidden=16,
                               aawe_temporal_channels=32)).eval()
    return model, load_clips(path, "train")


def test_codes_moved_off_the_origin_raise_the_mean_square_not_the_spread(setup):
    model, clips = setup
    before = posterior_spread(model, clips)
    encode = model.encode
    model.encode = lambda m, a: (lambda mu, lv: (mu + 3.0, lv))(*encode(m, a))
    after = posterior_spread(model, clips)
    model.encode = encode
    assert before["windows"] == after["windows"] > 0
    assert after["mu_mean_square"] > before["mu_mean_square"] + 8
    assert after["spread_median"] == pytest.approx(before["spread_median"], rel=1e-6)
    assert after["kl_per_window"] > before["kl_per_window"] + 4 * model.cfg.latent_dim
