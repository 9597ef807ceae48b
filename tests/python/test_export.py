"""The committed model files: manifest schema, hashes, sizes, and decoder parity with torch."""
import json
import os

import numpy as np
import pytest

from umcvae import skeleton
from umcvae.bank_entries import expand_entries
from umcvae.io_utils import sha256_file

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MODELS = os.path.join(ROOT, "public", "models")
PARITY = os.path.join(ROOT, "tests", "fixtures", "parity")


@pytest.fixture(scope="module")
def manifest():
    with open(os.path.join(MODELS, "manifest.json")) as f:
        return json.load(f)


def test_manifest_describes_the_files_it_ships(manifest):
    for name, info in manifest["files"].items():
        path = os.path.join(MODELS, name)
        assert os.path.getsize(path) == info["bytes"], name
        assert sha256_file(path) == info["sha256"], f"{name} changed after export"
    assert os.path.getsize(os.path.join(MODELS, manifest["decoder"]["file"])) <= 8 * 2**20
    assert os.path.getsize(os.path.join(MODELS, manifest["film_bank"]["file"])) <= 4 * 2**20


def test_manifest_schema(manifest):
    assert manifest["pose"]["channels"] == skeleton.POSE_CHANNELS
    assert manifest["pose"]["rot6d"] == "columns"
    assert manifest["skeleton"]["joints"] == list(skeleton.SMPL_JOINTS)
    assert manifest["skeleton"]["parents"] == list(skeleton.SMPL_PARENTS)
    assert np.asarray(manifest["skeleton"]["rest_joints_m"]).shape == (24, 3)
    bank = manifest["film_bank"]
    entries = expand_entries(bank["entries"], bank["count"])
    assert len(entries) == bank["count"]
    assert bank["dim"] == 2 * manifest["decoder"]["latent_dim"]
    actions = {a["id"] for a in manifest["actions"]}
    assert {e["action"] for e in entries} == actions, "every action needs bank entries"
    assert manifest["model"]["trained"] is True
    assert manifest["data"]["non_commercial"] is True


def test_bank_file_matches_manifest(manifest):
    bank = manifest["film_bank"]
    dtype = {"float16": "<f2", "float32": "<f4"}[bank["dtype"]]
    values = np.fromfile(os.path.join(MODELS, bank["file"]), dtype=dtype)
    assert values.size == bank["count"] * bank["dim"]
    assert np.isfinite(values).all()


def test_onnxruntime_matches_torch_goldens():
    import onnxruntime as ort
    with open(os.path.join(PARITY, "index.json")) as f:
        cases = json.load(f)
    decoder = os.path.join(MODELS, "decoder.onnx")
    assert {c["decoder_sha256"] for c in cases} == {sha256_file(decoder)}, \
        "parity fixtures are stale: run `python -m umcvae.parity`"
    session = ort.InferenceSession(decoder, providers=["CPUExecutionProvider"])
    load = lambda name, shape: np.fromfile(os.path.join(PARITY, name), dtype="<f4").reshape(shape)
    assert {(c["B"], c["T"]) for c in cases} == {(b, t) for b in (1, 8) for t in (40, 60, 120)}
    assert [i.name for i in session.get_inputs()] == ["z", "gamma", "beta"]
    for c in cases:
        b, t = c["B"], c["T"]
        from umcvae.onnx_feeds import decoder_feeds
        z, gamma, beta = (load(c[k], (b, 256)) for k in ("z", "gamma", "beta"))
        out = session.run(["motion"], decoder_feeds(z, gamma, beta, t))[0]
        assert out.shape == (b, t, 147)
        assert np.abs(out - load(c["motion"], (b, t, 147))).max() <= 1e-4, c["name"]


def test_sequence_golden_matches_onnxruntime_and_torch():
    """sequence.json: a three-segment sequence decoded in one pass from its per-frame FiLM schedule,
    through decoder.onnx and through the checkpoint's decoder, against the committed golden; and the
    seam smoothing of that motion against its golden."""
    import onnxruntime as ort
    import torch

    from umcvae.model import model_from_checkpoint
    from umcvae.motion.seam_smoothing import smooth_seams
    from umcvae.onnx_feeds import decoder_feeds
    from umcvae.schedule import schedule
    with open(os.path.join(PARITY, "sequence.json")) as f:
        c = json.load(f)
    decoder = os.path.join(MODELS, "decoder.onnx")
    assert c["decoder_sha256"] == sha256_file(decoder), "parity fixtures are stale: run `python -m umcvae.parity`"
    load = lambda name, shape: np.fromfile(os.path.join(PARITY, name), dtype="<f4").reshape(shape)
    b, t, s = c["B"], c["T"], len(c["frames"])
    z, rows, want = load(c["z"], (b, 256)), load(c["rows"], (b, s, 512)), load(c["motion"], (b, t, 147))
    film = np.stack([schedule(r, c["frames"], c["transition"], c["easing"]) for r in rows])
    session = ort.InferenceSession(decoder, providers=["CPUExecutionProvider"])
    got = session.run(["motion"], decoder_feeds(z, film[..., :256], film[..., 256:], t))[0]
    assert np.abs(got - want).max() <= 1e-4
    model, _ = model_from_checkpoint(os.path.join(ROOT, "export", "checkpoints", "umcvae_bandai10.pt"))
    f = torch.from_numpy(film)
    with torch.no_grad():
        got = model.decoder(torch.from_numpy(z), f[..., :256], f[..., 256:], None).numpy()
    assert np.abs(got - want).max() <= 1e-4
    assert np.abs(smooth_seams(want, c["frames"]) - load(c["smoothed"], (b, t, 147))).max() <= 1e-6


def test_torch_checkpoint_reproduces_goldens():
    import torch

    from umcvae.model import length_tensor, model_from_checkpoint
    model, _ = model_from_checkpoint(os.path.join(ROOT, "export", "checkpoints", "umcvae_bandai10.pt"))
    with open(os.path.join(PARITY, "index.json")) as f:
        cases = json.load(f)
    load = lambda name, shape: torch.from_numpy(np.fromfile(os.path.join(PARITY, name), dtype="<f4").reshape(shape))
    for case in (cases[0], cases[-1]):
        b, t = case["B"], case["T"]
        with torch.no_grad():
            out = model.decoder(load(case["z"], (b, 256)), load(case["gamma"], (b, 256)), load(case["beta"], (b, 256)),
                                length_tensor(t)).numpy()
        assert np.abs(out - load(case["motion"], (b, t, 147)).numpy()).max() <= 1e-5, case["name"]


def test_reexport_gives_identical_files(tmp_path):
    import shutil

    from umcvae.export import export
    shutil.copy(os.path.join(MODELS, "body.glb"), tmp_path / "body.glb")
    # metrics.json with the length table: the manifest takes the metrics without it
    metrics = json.load(open(os.path.join(MODELS, "metrics.json")))
    (tmp_path / "metrics.json").write_text(json.dumps({**metrics, "long_clips": {"windows": []}}))
    ckpt = os.path.join(ROOT, "export", "checkpoints", "umcvae_bandai10.pt")
    bank = os.path.join(ROOT, "export", "checkpoints", "film_bank_bandai10.npz")
    report = export(ckpt, bank, str(tmp_path), long_clips=os.path.join(ROOT, "docs", "long_clips.json"))
    assert report["parity_max_abs"] <= 1e-4
    for name in ("decoder.onnx", "film_bank.bin", "bank_map.bin"):
        assert sha256_file(tmp_path / name) == sha256_file(os.path.join(MODELS, name)), name
    fresh = json.load(open(tmp_path / "manifest.json"))
    shipped = json.load(open(os.path.join(MODELS, "manifest.json")))
    assert "long_clips" not in fresh["metrics"] and fresh["metrics"]["rows"] == metrics["rows"]
    fresh.pop("metrics"), shipped.pop("metrics")
    assert fresh == shipped


def test_export_refuses_a_missing_checkpoint(tmp_path, capsys):
    from umcvae.export import main
    assert main(["--checkpoint", str(tmp_path / "nope.pt"), "--out", str(tmp_path)]) == 2
    assert "nope.pt: no such file" in capsys.readouterr().err


def test_export_refuses_a_pickled_bank_before_the_onnx_export(tmp_path, monkeypatch):
    """The bank is an input: checked before the decoder is exported (minutes), not after."""
    from umcvae import export as export_module
    from umcvae.errors import InputError

    def exported(*_):
        raise AssertionError("the ONNX export ran before the bank was checked")

    monkeypatch.setattr(export_module, "decoder_onnx_bytes", exported)
    bank = tmp_path / "bank.npz"
    np.savez(bank, film=np.array([object()], dtype=object))
    with pytest.raises(InputError, match="cannot be read as a FiLM bank .npz file .*allow_pickle=False"):
        export_module.export(os.path.join(ROOT, "export", "checkpoints", "umcvae_bandai10.pt"), str(bank), str(tmp_path))
