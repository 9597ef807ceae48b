"""train_utils.config: the config files, their "base" chain and the shipped configs."""
import dataclasses
import json
import os

import pytest

from umcvae.model.config import ModelConfig
from umcvae.train import main
from umcvae.train_utils.config import Config, load_config

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))


def test_unknown_config_key_gives_a_clear_error(tmp_path, capsys):
    p = tmp_path / "bad.json"
    p.write_text(json.dumps({"model": {}, "train": {"batch_sise": 3}}))
    with pytest.raises(ValueError, match="unknown train config key.*batch_sise"):
        load_config(str(p))
    assert main(["--config", str(p)]) == 2
    assert "batch_sise" in capsys.readouterr().err
    with pytest.raises(ValueError, match="unknown config key"):
        Config.from_dict({"modle": {}})
    with pytest.raises(ValueError, match="batch_size"):
        Config.from_dict({"train": {"batch_size": 0}})


def test_a_config_takes_the_model_and_recipe_of_its_base(tmp_path):
    (tmp_path / "recipe.json").write_text(json.dumps({"name": "r", "model": {"instance_norm": False},
                                                      "train": {"lr": 0.002, "batch_size": 16, "minutes": 5}}))
    sub = tmp_path / "rows"
    sub.mkdir()
    (sub / "row.json").write_text(json.dumps({"name": "row", "base": "../recipe.json", "model": {"modulation": "bias"},
                                              "train": {"minutes": None, "max_steps": 9}}))
    cfg = load_config(str(sub / "row.json"))
    assert (cfg.name, cfg.train.lr, cfg.train.batch_size, cfg.train.minutes, cfg.train.max_steps) == ("row", 0.002, 16, None, 9)
    # the model block is inherited too, the row's keys over it
    assert cfg.model.modulation == "bias" and not cfg.model.instance_norm
    (tmp_path / "loop.json").write_text(json.dumps({"base": "loop.json"}))
    with pytest.raises(ValueError, match="comes back to itself"):
        load_config(str(tmp_path / "loop.json"))
    (tmp_path / "lost.json").write_text(json.dumps({"base": "nowhere.json"}))
    with pytest.raises(ValueError, match="lost.json: its base .*nowhere.json does not exist"):
        load_config(str(tmp_path / "lost.json"))
    with pytest.raises(ValueError, match="read by load_config"):
        Config.from_dict({"base": "recipe.json"})


def test_the_long_decodes_scoring_switches_need_long_decodes():
    with pytest.raises(ValueError, match="prior_decode_frames"):
        Config.from_dict({"train": {"prior_score_stride": 32}})
    with pytest.raises(ValueError, match="lambda_velocity"):
        Config.from_dict({"train": {"prior_decode_frames": 128, "prior_velocity": True}})
    cfg = Config.from_dict({"train": {"prior_decode_frames": 128, "prior_score_stride": 32, "prior_velocity": True,
                                      "lambda_velocity": 4.0}})
    assert cfg.train.prior_score_stride == 32 and cfg.train.prior_velocity


def test_shipped_configs_parse():
    folder = os.path.join(REPO, "export", "configs")
    names = {"bandai10.json", "smoke.json", "bandai10_equal_budget.json", "shipped_equal_budget.json", "wo_in.json",
             "wo_film.json", "wo_lr.json", "bandai18.json", "bandai10_any_length.json",
             "bandai10_any_length_periodic.json", "bandai10_window_overhang.json", "bandai10_clock_32.json",
             "bandai10_continuation.json", "bandai10_continuation_late.json"}
    assert names == set(os.listdir(folder))  # one recipe: what produces a shipped artifact or a table row
    cfgs = {n: load_config(os.path.join(folder, n)) for n in names}
    assert not cfgs["wo_in.json"].model.instance_norm
    assert cfgs["wo_film.json"].model.modulation == "bias"
    assert not cfgs["wo_lr.json"].model.latent_reinforcement
    # the any-length recipe with a periodic time encoding of the window's own length (its row in docs/experiments.md)
    periodic, any_length = cfgs["bandai10_any_length_periodic.json"], cfgs["bandai10_any_length.json"]
    assert periodic.model.time_encoding_period == periodic.model.window_frames == 64
    assert dataclasses.replace(periodic.model, time_encoding_period=0) == any_length.model
    # and with windows that run past their clip's ends
    overhang = cfgs["bandai10_window_overhang.json"]
    assert overhang.model == periodic.model and overhang.train.window_overhang == 48
    assert dataclasses.replace(overhang.train, window_overhang=0, minutes=None, release_checkpoint=None) == \
        dataclasses.replace(periodic.train, minutes=None, release_checkpoint=None)
    # and with a clock of half the window, the long decodes scored across every 64th frame and by their change
    clock_32 = cfgs["bandai10_clock_32.json"]
    assert dataclasses.replace(clock_32.model, time_encoding_period=64) == periodic.model
    assert clock_32.model.time_encoding_period == 32
    assert dataclasses.replace(clock_32.train, prior_score_stride=0, prior_velocity=False, minutes=None,
                               release_checkpoint=None) == dataclasses.replace(overhang.train, minutes=None,
                                                                               release_checkpoint=None)
    # and with the frames past the window under the pose L2
    continuation = cfgs["bandai10_continuation.json"]
    assert continuation.model == clock_32.model and continuation.train.continuation_l2 == 16
    assert dataclasses.replace(continuation.train, continuation_l2=0, release_checkpoint=None) == \
        dataclasses.replace(clock_32.train, release_checkpoint=None)
    # and with it only from the end of the plain-autoencoder phase
    late = cfgs["bandai10_continuation_late.json"]
    assert late.model == continuation.model and late.train.continuation_from == late.train.autoencoder_steps == 3000
    assert dataclasses.replace(late.train, continuation_from=0, release_checkpoint=None) == \
        dataclasses.replace(continuation.train, release_checkpoint=None)
    assert cfgs["bandai18.json"].model.num_actions == 18  # the 18-action set (data/bandai18.npz)
    # every config names its dataset (none is assumed); the name comes from the file
    assert {n: (c.train.dataset, c.train.dataset_name) for n, c in cfgs.items() if n.startswith("bandai18")} == \
        {"bandai18.json": ("data/bandai18.npz", "bandai18")}
    assert all(c.train.dataset == "data/bandai10.npz" and c.train.dataset_name == "bandai10"
               for n, c in cfgs.items() if n != "bandai18.json")
    # the ablations are of the shipped model's switches: its model block with one part taken away
    # (the equal-budget rows were trained before the any-length recipe: the root as a position,
    # windows of 64 frames; docs/experiments.md "Any length")
    shipped_model = {**dataclasses.asdict(cfgs["bandai10.json"].model), "decoder_root": "position"}
    assert dataclasses.asdict(cfgs["shipped_equal_budget.json"].model) == shipped_model
    for name, key in (("wo_in.json", "instance_norm"), ("wo_film.json", "modulation"), ("wo_lr.json", "latent_reinforcement")):
        diff = {k for k, v in dataclasses.asdict(cfgs[name].model).items() if v != shipped_model[k]}
        assert diff == {key}, (name, diff)
    assert cfgs["bandai10_equal_budget.json"].model == ModelConfig()  # the paper's UM-CVAE
    # one equal budget and one recipe for the five equal-budget rows, the shipped model's recipe
    recipe = lambda t: (t.batch_size, t.lr, t.lambda_kl, t.prior_z_rate, t.autoencoder_steps, t.num_threads)  # noqa: E731
    rows = ("bandai10_equal_budget.json", "shipped_equal_budget.json", "wo_in.json", "wo_film.json", "wo_lr.json")
    assert len({(cfgs[n].train.max_steps, cfgs[n].train.minutes) + recipe(cfgs[n].train) for n in rows}) == 1
    # ... which they take from it: the shipped train block with the equal budget's step count, its
    # plain-autoencoder phase and constant-LR hold scaled to it (the change term pinned: the rows were
    # trained without it)
    budget = ("max_steps", "minutes", "release_checkpoint", "autoencoder_steps", "lr_hold_steps", "lambda_velocity",
              "carried_state_rate")
    assert all(cfgs[n].train.lambda_velocity == 0 for n in rows)
    same = lambda t: {k: v for k, v in dataclasses.asdict(t).items() if k not in budget}  # noqa: E731
    assert all(same(cfgs[n].train) == same(cfgs["bandai10.json"].train) for n in rows)
    assert all(cfgs[n].train.autoencoder_steps < cfgs[n].train.max_steps for n in rows)
    assert cfgs["bandai10_equal_budget.json"].train.release_checkpoint is None
    # the shipped model is one from-scratch run within the 150-minute budget, released where the page's export reads
    shipped = cfgs["bandai10.json"].train
    assert shipped.minutes is not None and shipped.minutes <= 150
    assert shipped.release_checkpoint == "export/checkpoints/umcvae_bandai10.pt"
    with pytest.raises(ValueError, match="init_from"):
        Config.from_dict({"train": {"init_from": "x.pt"}})
    assert cfgs["bandai10.json"].train.lambda_agnostic > 0 and cfgs["bandai10.json"].train.prior_z_rate > 0
    with pytest.raises(ValueError, match="prior_z_rate"):
        Config.from_dict({"train": {"prior_z_rate": 1.5}})
