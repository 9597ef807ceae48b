"""umcvae.diagnose: the ladder's data, its z -> spectrum probe, and a few steps of each rung."""
import json

import numpy as np
import pytest

from umcvae.diagnose import main, ridge_r2, run, spectrum_targets

BODY = "public/models/body.glb"


def tiny_dataset(path, clips_per_action=6, frames=80):
    """Walks and waves of identity poses with a little noise: enough to exercise the rungs."""
    rng = np.random.default_rng(0)
    names = np.array(["walk", "run", "wave-right-hand"])
    ident = np.tile(np.array([1, 0, 0, 0, 1, 0], np.float32), 24)
    n = clips_per_action * 2
    poses = np.concatenate([ident, np.zeros(3, np.float32)])[None].repeat(n * frames, 0)
    poses += 0.05 * rng.standard_normal(poses.shape).astype(np.float32)
    action = np.array([0, 2] * clips_per_action)
    split = np.array([0] * (n - 4) + [1] * 4)
    np.savez(path, frames=poses, clip_start=np.arange(n) * frames, clip_length=np.full(n, frames),
             action=action, split=split, action_names=names)
    return str(path)


def test_ridge_probe_tells_a_linear_code_from_noise():
    rng = np.random.default_rng(0)
    x = rng.standard_normal((48, 16))
    assert ridge_r2(x, x @ rng.standard_normal((16, 5)), alpha=1e-3) > 0.95
    assert ridge_r2(x, rng.standard_normal((48, 5)), alpha=1.0) < 0.2


def test_spectrum_targets_are_the_1_to_4_hz_bins_of_the_limbs():
    t = np.arange(64) / 20.0
    joints = np.zeros((2, 64, 24, 3))
    joints[0, :, 21, 0] = np.sin(2 * np.pi * 2.5 * t)  # a right wrist waving at 2.5 Hz
    y = spectrum_targets(joints)
    assert y.shape[0] == 2 and np.abs(y[0]).max() > 10 and np.abs(y[1]).max() == 0


@pytest.mark.parametrize("rung", ["memorise", "autoencode"])
def test_each_rung_reports_limb_speed_ratios(tmp_path, rung):
    data = tiny_dataset(tmp_path / "d.npz")
    lines = []
    small = {"aage_channels": [16, 16, 32, 32, 32, 32], "aawe_node_channels": [6, 8, 6], "gagcn_gating_hidden": 8,
             "aawe_temporal_channels": 16, "latent_dim": 32, "decoder_hidden": 32, "time_encoding_dim": 32,
             "decoder_input": "mlp", "decoder_residual": True}
    final = run(rung, small, minutes=1.0, max_steps=3, lr=1e-3, batch_size=4, report_every=2, probe=True,
                data_path=data, body_path=BODY, emit=lines.append)
    rows = [json.loads(line) for line in lines]
    assert [r["step"] for r in rows] == [0, 2, 3]
    assert {"walk:ankles", "wave-right-hand:wrists", "z_phase_r2", "pose_mse"} <= set(rows[-1])
    assert rows[-1]["grad_norms"]["decoder_grus"] > 0
    assert isinstance(final["passed"], bool)


def test_cli_refuses_a_bad_model_override_and_a_missing_dataset(tmp_path, capsys):
    with pytest.raises(SystemExit):
        main(["memorise", "--model", "[1, 2]"])
    assert main(["memorise", "--data", str(tmp_path / "none.npz")]) == 2
    assert "none.npz" in capsys.readouterr().err


def test_every_action_widens_the_crops_not_the_probe(tmp_path):
    from umcvae.diagnose import LadderData
    data = tiny_dataset(tmp_path / "d.npz")
    d = np.load(data)
    d = dict(d)
    d["action"] = d["action"].copy()
    d["action"][0] = 1  # one training clip of "run"
    np.savez(tmp_path / "e.npz", **d)
    two = LadderData(str(tmp_path / "e.npz"), "autoencode")
    every = LadderData(str(tmp_path / "e.npz"), "autoencode", every_action=True)
    assert 0 not in two.train and 0 in every.train
    assert np.array_equal(two.probe[0].numpy(), every.probe[0].numpy())
    other_seed = LadderData(str(tmp_path / "e.npz"), "autoencode", seed=3)
    assert np.array_equal(two.probe[0].numpy(), other_seed.probe[0].numpy())  # the seed leaves the probe alone
