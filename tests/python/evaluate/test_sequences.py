"""umcvae.evaluate.sequences and its parts: the cross-fade baseline's root continuation, the seam
measures, and the command end to end on a tiny model."""
import json
import os

import numpy as np
import pytest
import torch

from umcvae.evaluate import seam_metrics as sm
from umcvae.evaluate.sequence_ops import crossfade, heading, segment_spans, to_pose

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
torch.set_num_threads(1)


def walker(frames, yaw, speed, height=0.0):
    """[frames, 147]: the root turned to `yaw`, walking along its heading; other joints at rest."""
    c, s = np.cos(yaw), np.sin(yaw)
    rot = np.tile(np.eye(3), (frames, 24, 1, 1))
    rot[:, 0] = [[c, 0, s], [0, 1, 0], [-s, 0, c]]
    t = np.arange(frames)[:, None]
    trans = np.hstack((s * speed * t, np.full_like(t, height, dtype=float), c * speed * t))
    return to_pose(rot, trans)


def test_crossfade_continues_the_root_and_heading():
    frames, tr = [30, 30], 8
    spans = segment_spans(frames, tr)
    assert spans == [(0, 34), (26, 60)]
    parts = [walker(b - a, np.pi / 2, 0.05) if k == 0 else walker(b - a, 0.0, 0.05, 0.1) for k, (a, b) in enumerate(spans)]
    out = crossfade(parts, frames, tr, "smooth")
    x, y, z = out[:, 144], out[:, 145], out[:, 146]
    steps = np.hypot(np.diff(x), np.diff(z))
    assert np.allclose(steps, 0.05, atol=1e-5)  # no jump, no stop
    assert np.allclose(z, 0, atol=1e-5)  # the second part was turned to the first's heading (+X)
    assert y[0] == 0 and y[-1] == pytest.approx(0.1) and np.all(np.diff(y) >= -1e-7)
    rot0 = out[:, :6].reshape(-1, 2, 3).transpose(0, 2, 1)
    last = np.column_stack((rot0[-1], np.cross(rot0[-1][:, 0], rot0[-1][:, 1])))
    assert heading(last) == pytest.approx(np.pi / 2)


def test_seam_measures():
    t = np.arange(40)
    # one joint turning at a constant rate: every change equal, the ratio is 1
    angle = 0.05 * t
    rot = np.tile(np.eye(3), (40, 24, 1, 1))
    rot[:, 1, 0, 0], rot[:, 1, 0, 1], rot[:, 1, 1, 0], rot[:, 1, 1, 1] = np.cos(angle), -np.sin(angle), np.sin(angle), np.cos(angle)
    assert sm.rotation_change(rot)[:, 1] == pytest.approx(np.full(39, 0.05))
    assert sm.rotation_ratio(rot, [20, 20], 4) == pytest.approx(1.0)
    joints = np.zeros((40, 24, 3))
    joints[:, 3, 0] = (t / 20.0) ** 3  # x = s^3: jerk 6 m/s^3
    assert sm.jerk(joints) == pytest.approx(np.full(37, 6.0))
    peak, area = sm.seam_jerk(joints, [20, 20], reference=6.0)[0]
    assert peak == pytest.approx(6.0) and area == pytest.approx(0.0, abs=1e-9)
    joints[20:, 5, 1] += 0.1  # a 10 cm jump of one joint at the seam
    d, rest = sm.transition_distance(joints, [20, 20])
    assert d[0] > rest


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    """A random small model, its bank over synthetic clips, an untrained recognizer."""
    from umcvae.bank import build_bank, save_bank
    from umcvae.evaluate.recognizer import ActionRecognizer, RecognizerConfig, save_recognizer
    from umcvae.model import ModelConfig, UMCVAE
    from umcvae.train_utils.data import load_clips
    from umcvae.train_utils.synthetic import make_synthetic_dataset
    d = tmp_path_factory.mktemp("seq")
    data = str(d / "synthetic.npz")
    make_synthetic_dataset(data, clips_per_action=4)
    torch.manual_seed(0)
    cfg = ModelConfig(num_actions=3, aawe_node_channels=(6, 8, 6), gagcn_gating_hidden=16, aawe_temporal_channels=32)
    model = UMCVAE(cfg).eval()
    torch.save({"config": {"model": cfg.to_dict()}, "model": model.state_dict()}, d / "model.pt")
    save_bank(build_bank(model, load_clips(data, "train"), per_group=2, stride=16), str(d / "bank.npz"))
    save_recognizer(ActionRecognizer(RecognizerConfig(num_classes=3)), str(d / "recognizer.pt"), {})
    return d, data


def test_command_on_a_tiny_case(tiny, capsys):
    from umcvae.evaluate.sequences import main
    d, data = tiny
    argv = ["--checkpoint", str(d / "model.pt"), "--bank", str(d / "bank.npz"), "--recognizer", str(d / "recognizer.pt"),
            "--body", os.path.join(ROOT, "public", "models", "body.glb"), "--data", data, "--n", "3", "--lengths", "40", "50",
            "--window", "32", "--long", "2", "--long-segments", "3", "--long-frames", "40", "--threads", "1",
            "--md", str(d / "sequences.md"), "--json", str(d / "sequences.json")]
    assert main(argv) == 0
    result = json.loads((d / "sequences.json").read_text())
    from umcvae.evaluate.sequences import LABELS, METHODS
    assert [m["method"] for m in result["methods"]] == [LABELS[m] for m in METHODS]
    assert result["methods"][0]["method"].endswith("(the page's)") and result["methods"][-1]["method"] == "alone + cross-fade (baseline)"
    assert [(m["kind"], m["easing"], m["smooth"]) for m in result["methods"]] == [tuple(m) for m in METHODS]
    assert result["methods"][0]["smooth"]
    assert any(not m["smooth"] and m["kind"] == "schedule" and m["easing"] == "linear"
               for m in result["methods"]), "no row without the smoothing to read it against"
    for m in result["methods"]:
        assert m["segments"] == 9 and 0 <= m["accuracy"] <= 1
        assert np.isfinite([m["rotation_ratio"]["mean"], m["peak_jerk"], m["auj"], m["transition_distance_cm"], m["limb_over_real"]]).all()
        assert m["inside_peak_jerk"] is None or m["inside_peak_jerk"] > 0
        assert 0 <= m["seam_peak_at_hands"] <= 1
    assert result["real"]["jerk_reference"] > 0
    assert [p["position"] for p in result["positions"]] == [1, 2, 3]
    assert all({"one_pass", "alone"} <= set(p) for p in result["positions"])
    md = (d / "sequences.md").read_text()
    assert "Peak Jerk" in md and "alone + cross-fade (baseline)" in md and "| 3 (80) |" in md
    assert "Peak Jerk" in capsys.readouterr().out
    # the README block, and the documents again from the saved result without decoding
    readme = d / "README.md"
    readme.write_text("# x\n<!-- sequences:start -->\nold\n<!-- sequences:end -->\nrest\n")
    assert main(["--render", str(d / "sequences.json"), "--md", str(d / "again.md"), "--json", str(d / "not.json"),
                 "--readme", str(readme)]) == 0
    assert (d / "again.md").read_text() == md and not (d / "not.json").exists()
    block = readme.read_text()
    assert "old" not in block and "Peak Jerk" in block and "Quality by a segment's position" not in block
    assert block.endswith("<!-- sequences:end -->\nrest\n")


def test_render_names_a_file_that_is_not_a_result(tmp_path):
    from umcvae.errors import InputError
    from umcvae.evaluate.sequences import load_result
    bad = tmp_path / "bad.json"
    bad.write_text('{"methods": []}')
    with pytest.raises(InputError, match=r"bad.json: lacks \['protocol'\]"):
        load_result(str(bad))


def test_a_checkpoint_decodes_a_sequence_in_one_pass_whose_first_segment_is_its_clip():
    """Before the first transition the one pass is the first segment decoded alone (one clock, causal)."""
    from umcvae.evaluate.sequences import SequenceDecoder
    repo = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
    dec = SequenceDecoder(os.path.join(repo, "export/checkpoints/umcvae_bandai10.pt"),
                          os.path.join(repo, "export/checkpoints/film_bank_bandai10.npz"))
    rows = dec.gen.film[[0, len(dec.gen.film) - 1]]
    z = np.random.default_rng(0).standard_normal(dec.d).astype(np.float32)
    seq = dec.one_pass(z, rows, [90, 30], 12, "linear", smooth=False)
    alone = dec.alone(z, rows[0], 84)
    np.testing.assert_allclose(seq[:84], alone, atol=1e-5)  # the transition starts at frame 84
    assert np.abs(seq[84:] - dec.alone(z, rows[0], 120)[84:]).max() > 1e-3


def test_middle_windows_face_plus_z_wherever_the_path_has_turned():
    """A segment's window is scored as the recognizer's windows start: at the origin facing +Z."""
    from umcvae.body.rotation import matrix_to_rot6d
    from umcvae.evaluate.sequences import middle_windows
    from umcvae.motion_joints import JointsFromPoses
    joints_fn = JointsFromPoses(os.path.join(ROOT, "public", "models", "body.glb"))
    frames, t = [40, 40], 80
    rng = np.random.default_rng(0)
    base = np.zeros((t, 147), dtype=np.float32)
    small = torch.from_numpy(rng.normal(0, 0.2, (t, 24, 3)).astype(np.float32))
    base[:, :144] = matrix_to_rot6d(torch.linalg.matrix_exp(_skew(small))).reshape(t, -1).numpy()
    base[:, 144:] = np.cumsum(rng.normal(0, 0.02, (t, 3)), axis=0)
    turned = base.copy()
    yaw = np.pi / 2  # the whole path turned a quarter to the left, moved 3 m away
    r = torch.tensor([[np.cos(yaw), 0, np.sin(yaw)], [0, 1, 0], [-np.sin(yaw), 0, np.cos(yaw)]], dtype=torch.float32)
    from umcvae.body.rotation import rot6d_to_matrix
    root = rot6d_to_matrix(torch.from_numpy(base[:, :6]))
    turned[:, :6] = matrix_to_rot6d(r @ root).numpy()
    turned[:, 144:] = (base[:, 144:] @ r.numpy().T) + np.array([3.0, 0.0, -1.0], dtype=np.float32)
    a, b = middle_windows(joints_fn, base, frames, 16), middle_windows(joints_fn, turned, frames, 16)
    assert len(a) == 2 and a[0].shape == (16, 24, 3)
    for x, y in zip(a, b):
        np.testing.assert_allclose(x, y, atol=1e-4)
        np.testing.assert_allclose(x[0, 0, [0, 2]], 0.0, atol=1e-5)  # starts at the origin


def _skew(v: torch.Tensor) -> torch.Tensor:
    z = torch.zeros_like(v[..., 0])
    return torch.stack([torch.stack([z, -v[..., 2], v[..., 1]], -1), torch.stack([v[..., 2], z, -v[..., 0]], -1),
                        torch.stack([-v[..., 1], v[..., 0], z], -1)], -2)


def test_inside_peak_jerk_reads_only_windows_clear_of_the_seams():
    rng = np.random.default_rng(3)
    joints = rng.standard_normal((120, 2, 3)) * 1e-3
    joints[60:] += 0.5  # a jump at the seam only
    inside = sm.inside_peak_jerk(joints, [60, 60])
    assert inside and max(inside) < 0.01 * max(p for p, _ in sm.seam_jerk(joints, [60, 60], 0.0))
    assert sm.inside_peak_jerk(joints[:30], [15, 15]) == []


def test_seam_peak_joints_name_the_joint_that_jumps():
    joints = np.zeros((80, 24, 3))
    joints[40:, 22] += 0.3  # the left hand jumps at the seam
    assert sm.seam_peak_joints(joints, [40, 40]) == [22]
    assert 22 in sm.HAND_JOINTS
