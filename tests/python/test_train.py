"""umcvae.train: overfitting, exact resume, windows, mirroring, DDP under torchrun, reruns."""
import json
import math
import os
import subprocess
import sys
import time

import numpy as np
import pytest
import torch

from umcvae.model.config import ModelConfig
from umcvae.train import Trainer, main
from umcvae.train_utils.config import Config
from umcvae.train_utils.schedule import learning_rate
from umcvae.train_utils.data import VertexLossBody
from umcvae.train_utils.synthetic import make_synthetic_dataset

torch.set_num_threads(1)
REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


@pytest.fixture(scope="module")
def dataset(tmp_path_factory):
    path = str(tmp_path_factory.mktemp("data") / "synthetic.npz")
    make_synthetic_dataset(path)
    return path


def small_config(dataset, **train):
    base = {"dataset": dataset, "body": None, "batch_size": 4, "max_steps": 6, "log_every": 1,
            "num_threads": 1, "warmup_steps": 2, "mirror": True}
    base.update(train)
    return Config.from_dict({"name": "t", "model": {"num_actions": 3, "aawe_node_channels": [6, 8, 6],
                                                    "gagcn_gating_hidden": 16, "aawe_temporal_channels": 32},
                             "train": base})


def test_a_config_without_a_dataset_is_refused_by_name(tmp_path):
    cfg = small_config(None)
    with pytest.raises(ValueError, match=r"config 't': train.dataset is required.*umcvae.data.prepare"):
        Trainer(cfg, str(tmp_path / "run"), quiet=True)


class ToyBody(torch.nn.Module):
    """Stands in for the body issue's BodyModel: vertices = root translation + rotated offsets."""

    def __init__(self):
        super().__init__()
        self.register_buffer("offsets", torch.randn(24, 5, 3, generator=torch.Generator().manual_seed(0)) * 0.1)

    def forward(self, pose, shape=None, vertex_subset=None):
        from umcvae.body.rotation import rot6d_to_matrix
        rot = rot6d_to_matrix(pose[:, :144].reshape(-1, 24, 6))
        verts = (rot[:, :, None] @ self.offsets[None, ..., None]).squeeze(-1) + pose[:, None, None, 144:]
        verts = verts.reshape(len(pose), -1, 3)
        joints = pose[:, None, 144:].expand(-1, 24, 3)
        return joints, verts if vertex_subset is None else verts[:, vertex_subset]


def test_overfit_8_windows_cuts_loss_tenfold_within_60s(dataset, tmp_path):
    cfg = Config.from_dict({"name": "overfit", "model": {"num_actions": 3}, "train": {
        "dataset": dataset, "body": None, "batch_size": 8, "fixed_windows": 8, "max_steps": 400,
        "lr": 2e-3, "warmup_steps": 10, "log_every": 10, "num_threads": 1, "mirror": False}})
    trainer = Trainer(cfg, str(tmp_path / "overfit"), quiet=True)
    first = trainer.train_step()["pose"]
    t0 = time.perf_counter()
    trainer.fit(max_wall_s=60, stop_below_pose=first / 10)
    seconds = time.perf_counter() - t0
    assert trainer.last_losses["pose"] <= first / 10, (first, trainer.last_losses, trainer.step)
    assert seconds < 60


def test_resume_gives_the_same_next_step_loss(dataset, tmp_path):
    cfg = small_config(dataset, max_steps=6)
    ref = Trainer(cfg, str(tmp_path / "ref"), quiet=True)
    ref_losses = [ref.train_step()["total"] for _ in range(5)]

    # the "killed" run: stops after 3 steps (fit saves its checkpoint on the way out)
    Trainer(cfg, str(tmp_path / "run"), quiet=True).fit(stop_at_step=3)
    resumed = Trainer(cfg, str(tmp_path / "run"), resume=True, quiet=True)
    assert resumed.step == 3
    nxt = [resumed.train_step()["total"] for _ in range(2)]
    assert nxt == ref_losses[3:5]


def test_a_run_releases_one_phase_with_its_steps_and_minutes(dataset, tmp_path):
    release = str(tmp_path / "release.pt")
    Trainer(small_config(dataset, max_steps=3, release_checkpoint=release), str(tmp_path / "p1"), quiet=True).fit()
    rel = torch.load(release, weights_only=True)
    assert rel["steps"] == 3 and [p["steps"] for p in rel["phases"]] == [3]
    assert set(rel) >= {"config", "model", "train_minutes", "final_losses", "dataset"}
    # float16 weights on disk; the loaded model computes in float32 with those values
    assert rel["weights_dtype"] == "float16" and all(v.dtype == torch.float16 for v in rel["model"].values()
                                                      if v.is_floating_point())
    from umcvae.model import model_from_checkpoint
    model, _ = model_from_checkpoint(release)
    first = next(iter(k for k, v in rel["model"].items() if v.is_floating_point()))
    loaded = model.state_dict()[first]
    assert loaded.dtype == torch.float32 and torch.equal(loaded, rel["model"][first].float())
    # an older float32 release is re-released as float16, everything else kept
    old = {**rel, "model": {k: v.float() if v.is_floating_point() else v for k, v in rel["model"].items()}}
    old.pop("weights_dtype")
    torch.save(old, tmp_path / "old.pt")
    assert main(["--release", str(tmp_path / "old.pt"), "--out", str(tmp_path / "new.pt")]) == 0
    new = torch.load(tmp_path / "new.pt", weights_only=True)
    assert new["weights_dtype"] == "float16" and new["steps"] == 3 and torch.equal(new["model"][first], rel["model"][first])


def test_seed_makes_runs_repeatable(dataset, tmp_path):
    runs = []
    for name in ("a", "b"):  # one after the other: the noise comes from torch's global RNG
        t = Trainer(small_config(dataset), str(tmp_path / name), quiet=True)
        runs.append([t.train_step()["total"] for _ in range(2)])
    assert runs[0] == runs[1]


def test_vertex_loss_through_the_body(dataset, tmp_path):
    trainer = Trainer(small_config(dataset), str(tmp_path / "v"), quiet=True)
    trainer.vertex_body = VertexLossBody(ToyBody(), count=16)
    assert trainer.vertex_body.subset.shape == (16,)
    rec = trainer.train_step()
    assert rec["vertex"] > 0 and np.isfinite(rec["total"])


def test_lr_schedule_warms_up_then_decays():
    tc = small_config("x").train
    lrs = [learning_rate(s, 100, tc) for s in range(100)]
    assert lrs[0] < lrs[2] and max(lrs) <= tc.lr and lrs[-1] < 0.1 * tc.lr


def test_lr_hold_keeps_the_lr_then_decays_over_the_rest():
    tc = small_config("x", warmup_steps=0, lr_hold_steps=40).train
    lrs = [learning_rate(s, 100, tc) for s in range(101)]
    assert all(lr == tc.lr for lr in lrs[:41])
    assert all(a > b for a, b in zip(lrs[41:], lrs[42:])) and lrs[100] == pytest.approx(tc.lr * tc.min_lr_ratio)
    with pytest.raises(ValueError, match="lr_hold_steps"):
        small_config("x", lr_hold_steps=-1)


def test_lr_after_hold_starts_the_decay_lower():
    tc = small_config("x", warmup_steps=0, lr_hold_steps=40, lr=1e-3, lr_after_hold=3e-4).train
    lrs = [learning_rate(s, 100, tc) for s in range(101)]
    assert all(lr == 1e-3 for lr in lrs[:40])  # the plain autoencoder's steps
    assert lrs[40] == pytest.approx(3e-4) and all(a > b for a, b in zip(lrs[40:], lrs[41:]))
    assert lrs[100] == pytest.approx(3e-4 * tc.min_lr_ratio)
    with pytest.raises(ValueError, match="lr_after_hold"):
        small_config("x", lr_after_hold=0.0)


def test_action_repeats_are_checked(dataset, tmp_path):
    with pytest.raises(ValueError, match="whole numbers >= 1"):
        small_config(dataset, action_repeats={"a": 0})
    with pytest.raises(ValueError, match="not actions of"):
        Trainer(small_config(dataset, action_repeats={"no-such-action": 2}), str(tmp_path / "run"), quiet=True)


def test_torchrun_two_cpu_processes(dataset, tmp_path):
    cfg = small_config(dataset, max_steps=3, batch_size=2).to_dict()
    cfg["name"] = "ddp"
    p = tmp_path / "ddp.json"
    p.write_text(json.dumps(cfg))
    torchrun = os.path.join(os.path.dirname(sys.executable), "torchrun")
    env = dict(os.environ, OMP_NUM_THREADS="1")
    r = subprocess.run([torchrun, "--nproc_per_node", "2", "--master_port", "29517", "-m", "umcvae.train",
                        "--config", str(p), "--runs", str(tmp_path / "runs")],
                       capture_output=True, text=True, timeout=60, env=env)
    assert r.returncode == 0, r.stderr[-3000:]
    final = json.load(open(tmp_path / "runs" / "ddp" / "final.json"))
    assert final["world_size"] == 2 and final["steps"] == 3


def test_agnostic_adversary_trains_and_resumes_exactly(dataset, tmp_path):
    cfg = small_config(dataset, max_steps=6, lambda_agnostic=0.5, prior_z_rate=0.5)
    full = Trainer(cfg, str(tmp_path / "full"), quiet=True)
    full.fit()
    assert "agnostic" in full.last_losses and "adversary_acc" in full.last_losses
    part = Trainer(cfg, str(tmp_path / "part"), quiet=True)
    part.fit(stop_at_step=3)
    resumed = Trainer(cfg, str(tmp_path / "part"), resume=True, quiet=True)
    resumed.fit()
    for name, p in full.adversary.state_dict().items():
        assert torch.allclose(p, resumed.adversary.state_dict()[name], atol=1e-6), name
    for name, p in full.model.state_dict().items():
        assert torch.allclose(p, resumed.model.state_dict()[name], atol=1e-5), name
    rel = torch.load(str(tmp_path / "full" / "checkpoint.pt"), weights_only=True)
    assert "adversary" in rel  # in the run checkpoint, for --resume; not in the release
    from umcvae.train_utils.run_state import release_dict
    assert "adversary" not in release_dict(rel)


def test_spectrum_prior_loss_trains_and_logs_its_term(dataset, tmp_path):
    cfg = small_config(dataset, max_steps=3, prior_z_rate=0.5, prior_loss="spectrum")
    trainer = Trainer(cfg, str(tmp_path / "spec"), quiet=True)
    trainer.fit()
    assert trainer.step == 3 and math.isfinite(trainer.last_losses["total"])
    assert "prior_spectrum" in trainer.last_losses


def test_the_autoencoder_steps_train_on_pose_l2_alone_then_the_full_loss(dataset, tmp_path):
    trainer = Trainer(small_config(dataset, autoencoder_steps=2, prior_z_rate=1.0, lambda_agnostic=0.1, lambda_kl=1.0),
                      str(tmp_path / "ae"), quiet=True)
    trainer.vertex_body = VertexLossBody(ToyBody(), count=16)
    first = trainer.train_step()
    assert first["total"] == first["pose"] and "vertex" not in first and "agnostic" not in first
    trainer.train_step()
    full = trainer.train_step()  # step 3: prior-z windows, KL, vertex loss and adversary
    assert {"vertex", "agnostic"} <= set(full) and full["total"] > full["pose"] + full["kl"] * 0.99



def test_carried_state_windows_start_from_the_previous_batch_and_resume_exactly(dataset, tmp_path):
    """train.carried_state_rate: after the autoencoder steps, windows start from a mix with another
    window's final state of the previous batch; that state is in the run checkpoint, so --resume
    continues the same run."""
    cfg = small_config(dataset, max_steps=6, autoencoder_steps=2, carried_state_rate=1.0)
    probe = Trainer(cfg, str(tmp_path / "probe"), quiet=True)
    probe.train_step()
    probe.train_step()
    assert probe.carried is None  # the plain-autoencoder steps carry nothing
    probe.train_step()
    layers, hidden = len(probe.model.decoder.grus), probe.model.decoder.grus[0].hidden_size
    assert probe.carried.shape == (layers, 4, hidden) and not probe.carried.requires_grad
    state, weight = probe.carried_batch(4)
    assert torch.equal(state, probe.carried.roll(1, dims=1)) and ((weight >= 0) & (weight < 1)).all()
    full = Trainer(cfg, str(tmp_path / "full"), quiet=True)
    full.fit()
    part = Trainer(cfg, str(tmp_path / "part"), quiet=True)
    part.fit(stop_at_step=4)
    resumed = Trainer(cfg, str(tmp_path / "part"), resume=True, quiet=True)
    assert torch.equal(resumed.carried, part.carried)
    resumed.fit()
    for name, p in full.model.state_dict().items():
        assert torch.allclose(p, resumed.model.state_dict()[name], atol=1e-5), name


def test_a_carried_state_of_weight_zero_is_the_decoder_itself():
    from umcvae.model import UMCVAE
    model = UMCVAE(ModelConfig(num_actions=3, aawe_node_channels=(6, 8, 6), gagcn_gating_hidden=16,
                               aawe_temporal_channels=32, decoder_initial_state=True, decoder_gru_layers=2)).eval()
    z, gamma, beta = torch.randn(3, 256), 1 + 0.2 * torch.randn(3, 256), 0.2 * torch.randn(3, 256)
    from umcvae.model import length_tensor
    with torch.no_grad():
        plain = model.decoder(z, gamma, beta, length_tensor(20))
        same, state = model.decoder.decode_carried(z, gamma, beta, length_tensor(20), torch.randn(2, 3, 256), torch.zeros(3))
        moved, _ = model.decoder.decode_carried(z, gamma, beta, length_tensor(20), torch.randn(2, 3, 256), torch.ones(3))
    assert torch.allclose(plain, same, atol=1e-6) and state.shape == (2, 3, 256)
    assert (plain - moved).abs().max() > 1e-3


def test_a_second_run_without_resume_leaves_the_first_intact(dataset, tmp_path, capsys):
    cfg = small_config(dataset, max_steps=3)
    run = tmp_path / "t"
    Trainer(cfg, str(run), quiet=True).fit()
    before = {f: (run / f).read_bytes() for f in ("checkpoint.pt", "train.jsonl", "final.json")}
    (tmp_path / "cfg.json").write_text(json.dumps(cfg.to_dict()))
    assert main(["--config", str(tmp_path / "cfg.json"), "--runs", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err == (f"error: {run}: holds a run already (checkpoint.pt, train.jsonl, final.json), refused to replace "
                   "it: continue it with --resume, give a new --name, or start it afresh with --overwrite\n")
    assert {f: (run / f).read_bytes() for f in before} == before
    Trainer(small_config(dataset, max_steps=2), str(run), quiet=True, overwrite=True).fit()
    assert torch.load(run / "checkpoint.pt", weights_only=True)["step"] == 2


def test_resume_refuses_another_train_config_or_dataset_unless_allowed(dataset, tmp_path):
    run = str(tmp_path / "t")
    Trainer(small_config(dataset, max_steps=4), run, quiet=True).fit(stop_at_step=2)
    with pytest.raises(ValueError, match=r"other settings than this --resume gives \(train.lr 0.0005 -> 0.001; "
                                         r"train.max_steps 4 -> 9\)"):
        Trainer(small_config(dataset, max_steps=9, lr=1e-3), run, resume=True, quiet=True)
    other = str(tmp_path / "other.npz")
    make_synthetic_dataset(other, seed=5)
    with pytest.raises(ValueError, match=r"\(train.dataset .* -> .*other.npz\"; train.dataset_name \"synthetic\" -> \"other\"; dataset_sha256 [0-9a-f]{12}\.\.\. ->"):
        Trainer(small_config(other, max_steps=4), run, resume=True, quiet=True)
    resumed = Trainer(small_config(dataset, max_steps=9), run, resume=True, quiet=True, allow_config_change=True)
    resumed.fit()
    ckpt = torch.load(os.path.join(run, "checkpoint.pt"), weights_only=True)
    assert ckpt["config_changes"] == [{"at_step": 2, "changes": {"train.max_steps": [4, 9]}}]
    assert json.load(open(os.path.join(run, "final.json")))["config_changes"] == ckpt["config_changes"]


def test_resume_removes_stale_temporaries_and_logs_each_step_once(dataset, tmp_path):
    cfg = small_config(dataset, max_steps=6)
    run = tmp_path / "t"
    Trainer(cfg, str(run), quiet=True).fit(stop_at_step=3)
    # a kill -9 after the checkpoint at step 3: two more rows logged, a write cut short
    with open(run / "train.jsonl", "a") as f:
        f.write(json.dumps({"step": 4}) + "\n" + json.dumps({"step": 5}) + "\n" + '{"step": 6, "to')
    (run / ".tmp-abc123").write_bytes(b"\0" * 1000)
    Trainer(cfg, str(run), resume=True, quiet=True).fit()
    assert not (run / ".tmp-abc123").exists()
    steps = [json.loads(line)["step"] for line in (run / "train.jsonl").read_text().splitlines()]
    assert steps == [1, 2, 3, 4, 5, 6]


def test_prior_decode_frames_trains_the_prior_rows_past_the_window(dataset, tmp_path):
    """train.prior_decode_frames: a step reads the window and its clip's next frames, decodes the
    prior-z rows for all of them and scores them; settings that cannot work are refused by name."""
    cfg = small_config(dataset, prior_decode_frames=128, prior_z_rate=0.5, prior_loss="spectrum",
                       carried_state_rate=0.5)
    trainer = Trainer(cfg, str(tmp_path / "long"), quiet=True)
    assert trainer.next_batch()[0].shape[1] == 128
    for _ in range(2):  # the second step starts some windows from the first's carried states
        rec = trainer.train_step()
    assert np.isfinite(rec["prior_spectrum"]) and np.isfinite(rec["pose"])
    for bad, match in (({"prior_decode_frames": 100}, "multiple of model.window_frames"),
                       ({"prior_decode_frames": 128, "prior_loss": "l2"}, "prior_loss")):
        with pytest.raises(ValueError, match=match):
            Trainer(small_config(dataset, prior_z_rate=0.5, **bad), str(tmp_path / "bad"), quiet=True)


def test_the_continuation_l2_starts_at_continuation_from(dataset, tmp_path):
    """train.continuation_from: the frames past the window are scored only from that step on."""
    cfg = small_config(dataset, max_steps=4, prior_decode_frames=128, prior_z_rate=0.5, prior_loss="spectrum",
                       continuation_l2=16, continuation_from=2)
    trainer = Trainer(cfg, str(tmp_path / "late"), quiet=True)
    before = [trainer.train_step() for _ in range(2)]
    after = trainer.train_step()
    assert all("continuation" not in rec for rec in before)
    assert math.isfinite(after["continuation"]) and after["continuation"] > 0
    with pytest.raises(ValueError, match="continuation_from"):
        small_config(dataset, continuation_from=-1)
