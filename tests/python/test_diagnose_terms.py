"""umcvae.diagnose_terms: the recipe with only the named terms on, and a few steps from a checkpoint."""
import json

import pytest

from umcvae.diagnose_terms import TERMS, recipe_with, run_terms
from umcvae.train import Trainer
from umcvae.train_utils.config import Config
from umcvae.train_utils.config import TrainConfig
from umcvae.train_utils.synthetic import make_synthetic_dataset

RECIPE = {"lambda_kl": 1e-5, "prior_z_rate": 0.5, "lambda_agnostic": 0.01, "lambda_vertex": 1.0,
          "autoencoder_steps": 600, "min_lr_ratio": 0.05, "warmup_steps": 200}


def test_only_the_named_terms_stay_on_at_a_constant_rate():
    tc = TrainConfig(**RECIPE)
    control = recipe_with(tc, set())
    assert (control.lambda_kl, control.prior_z_rate, control.lambda_agnostic, control.lambda_vertex) == (0, 0, 0, 0)
    assert (control.autoencoder_steps, control.min_lr_ratio, control.warmup_steps) == (0, 1.0, 0)
    kl_prior = recipe_with(tc, {"kl", "prior"})
    assert (kl_prior.lambda_kl, kl_prior.prior_z_rate, kl_prior.lambda_agnostic) == (1e-5, 0.5, 0)
    every = recipe_with(tc, set(TERMS))
    assert (every.lambda_vertex, every.lambda_kl, every.lambda_agnostic) == (1.0, 1e-5, 0.01)


@pytest.mark.parametrize("terms", [set(), {"kl", "prior", "adversary"}])
def test_terms_train_on_from_a_plain_autoencoders_checkpoint(tmp_path, terms):
    data = str(tmp_path / "d.npz")
    make_synthetic_dataset(data)
    cfg = {"name": "t", "model": {"num_actions": 3, "aawe_node_channels": [6, 8, 6], "gagcn_gating_hidden": 16,
                                  "aawe_temporal_channels": 32},
           "train": {"dataset": data, "body": None, "batch_size": 4, "max_steps": 2, "num_threads": 1,
                     "autoencoder_steps": 2, **{k: v for k, v in RECIPE.items() if k not in ("autoencoder_steps", "lambda_vertex")}}}
    (tmp_path / "cfg.json").write_text(json.dumps(cfg))
    Trainer(Config.from_dict(json.loads(json.dumps(cfg))), str(tmp_path / "ae"), quiet=True).fit()
    rows = run_terms(str(tmp_path / "ae" / "checkpoint.pt"), str(tmp_path / "cfg.json"), terms, 2, data,
                     "public/models/body.glb")
    assert [r["at"] for r in rows] == ["before", "after"] and rows[1]["steps"] == [2, 4]
    assert {"prior", "recon"} <= set(rows[1]) and rows[1]["terms"] == sorted(terms)


def test_a_checkpoint_without_the_adversary_gets_a_fresh_one_and_resume_still_refuses(tmp_path):
    data = str(tmp_path / "d.npz")
    make_synthetic_dataset(data)
    model = {"num_actions": 3, "aawe_node_channels": [6, 8, 6], "gagcn_gating_hidden": 16, "aawe_temporal_channels": 32}
    plain = {"name": "t", "model": model, "train": {"dataset": data, "body": None, "batch_size": 4, "max_steps": 2,
                                                    "num_threads": 1, "lambda_vertex": 0.0}}
    Trainer(Config.from_dict(plain), str(tmp_path / "ae"), quiet=True).fit()
    recipe = {**plain, "train": {**plain["train"], "lambda_agnostic": 0.01}}
    (tmp_path / "cfg.json").write_text(json.dumps(recipe))
    rows = run_terms(str(tmp_path / "ae" / "checkpoint.pt"), str(tmp_path / "cfg.json"), {"adversary"}, 2, data,
                     "public/models/body.glb")
    assert rows[1]["steps"] == [2, 4]
    with pytest.raises(ValueError, match=r"train.lambda_agnostic 0.0 -> 0.01"):
        Trainer(Config.from_dict(recipe), str(tmp_path / "ae"), resume=True, quiet=True)
    with pytest.raises(ValueError, match="without lambda_agnostic"):
        Trainer(Config.from_dict(recipe), str(tmp_path / "ae"), resume=True, quiet=True, allow_config_change=True)
