"""umcvae.bank: windows, farthest-point choice, the bank file; umcvae.sample's filmstrip."""
import numpy as np
import pytest
import torch

from umcvae.bank import BANK_KEYS, build_bank, farthest_point_order, kmeans_medoids, load_bank, main, save_bank, window_starts
from umcvae.model import ModelConfig, UMCVAE
from umcvae.train_utils.data import load_clips
from umcvae.train_utils.synthetic import make_synthetic_dataset

torch.set_num_threads(1)


@pytest.fixture(scope="module")
def clips(tmp_path_factory):
    path = str(tmp_path_factory.mktemp("bank") / "synthetic.npz")
    make_synthetic_dataset(path, clips_per_action=6)
    return load_clips(path, "train")


def small_model(**kw):
    torch.manual_seed(0)
    return UMCVAE(ModelConfig(num_actions=3, aawe_node_channels=(6, 8, 6), gagcn_gating_hidden=16,
                              aawe_temporal_channels=32, **kw)).eval()


def test_window_starts_cover_the_clip():
    assert window_starts(30, 64, 16).tolist() == [0]
    assert window_starts(64, 64, 16).tolist() == [0]
    assert window_starts(100, 64, 16).tolist() == [0, 16, 32, 36]


def test_farthest_point_order_starts_at_the_medoid_and_spreads():
    x = np.array([[0.0, 0], [0.1, 0], [5, 5], [-5, -5], [0.05, 0.02]])
    order = farthest_point_order(x, 3)
    assert order[0] in (0, 1, 4)
    assert set(order[1:]) == {2, 3}
    assert len(farthest_point_order(x, 10)) == 5


def test_kmeans_medoids_pick_one_typical_row_per_mode():
    rng = np.random.default_rng(0)
    modes = np.array([[0.0, 0.0], [10.0, 0.0], [0.0, 10.0]])
    x = np.concatenate([m + rng.normal(0, 0.3, (40, 2)) for m in modes] + [np.array([[30.0, 30.0]])])
    picked = kmeans_medoids(x, 4)
    assert len(set(picked.tolist())) == 4
    near = [np.linalg.norm(x[picked] - m, axis=1).min() for m in modes]
    assert max(near) < 0.5  # one row close to the centre of each mode...
    fps = farthest_point_order(x, 4)
    assert 120 in fps.tolist()  # ...where farthest-point sampling takes the outlier early
    assert len(kmeans_medoids(x[:3], 10)) == 3


def test_bank_per_group_limit_and_labels(clips, tmp_path):
    bank = build_bank(small_model(), clips, per_group=2, stride=16)
    groups = {}
    for a, s in zip(bank["action"], bank["style"]):
        groups[(a, s)] = groups.get((a, s), 0) + 1
    assert max(groups.values()) <= 2
    assert set(bank["action"]) == {0, 1, 2}
    assert bank["film"].shape == (len(bank["action"]), 512) and bank["film"].dtype == np.float32
    # each entry's clip is a training clip of the same action
    by_name = {n: a for n, a in zip(clips.name, clips.action)}
    assert all(by_name[c] == a for c, a in zip(bank["clip"], bank["action"]))
    path = str(tmp_path / "bank.npz")
    save_bank(bank, path)
    loaded = load_bank(path)
    assert set(BANK_KEYS) <= set(loaded) and np.array_equal(loaded["film"], bank["film"])


def test_bias_ablation_bank_has_gamma_one(clips):
    bank = build_bank(small_model(modulation="bias"), clips)
    assert len(bank["film"]) == 3
    assert np.allclose(bank["film"][:, :256], 1.0)


def test_cli_builds_bank_and_sample_image(clips, tmp_path):
    from umcvae.sample import draw_filmstrip, generate
    model = small_model()
    ckpt = tmp_path / "model.pt"
    cfg = {"model": model.cfg.to_dict(), "train": {"dataset": clips_path(clips, tmp_path)}}
    torch.save({"config": cfg, "model": model.state_dict()}, ckpt)
    out = tmp_path / "bank.npz"
    assert main(["--checkpoint", str(ckpt), "--out", str(out), "--per-group", "3"]) == 0
    bank = load_bank(str(out))
    motion, rows = generate(model, bank, 1, n=2, frames=40, seed=0)
    assert motion.shape == (2, 40, 147) and (bank["action"][rows] == 1).all()
    joints = np.zeros((2, 40, 24, 3))
    joints[..., 1] = np.linspace(0, 1.7, 24)[None, None]
    png = tmp_path / "strip.png"
    draw_filmstrip(joints, str(png), "test", ["a", "b"], columns=4)
    assert png.stat().st_size > 1000


def clips_path(clips, tmp_path):
    """Write the clips back into a dataset file (the CLI reads the checkpoint's dataset path)."""
    path = str(tmp_path / "ds.npz")
    np.savez(path, frames=clips.frames.numpy(), clip_start=clips.start, clip_length=clips.length,
             action=clips.action, style=clips.style, action_names=np.asarray(clips.action_names),
             style_names=np.asarray(clips.style_names), clip_name=clips.name,
             split=np.zeros(len(clips), np.int8), fps=20, translation_scale=1.0,
             mirror_action=np.arange(len(clips.action_names)))
    return path
