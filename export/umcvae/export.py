"""Export what the page loads: decoder.onnx, film_bank.bin, bank_map.bin and manifest.json (issue 5).

`python -m umcvae.export [--checkpoint export/checkpoints/umcvae_bandai10.pt]
                         [--bank export/checkpoints/film_bank_bandai10.npz] [--out public/models]`
`python -m umcvae.export --row NAME`: an equal-budget row of the evaluation, into public/models/NAME/
(umcvae.rows); an --out that is a sub-folder (bandai18) gets the shipped body; after any export
public/models/index.json is rewritten from the folders present (umcvae.model_index).

Every file is written atomically and the manifest last, with the sha256 of every file it names:
a crashed export leaves the previous model intact, and a page that finds a hash mismatch refuses
to run. Re-exporting the same checkpoint gives byte-identical files.
"""
import argparse
import io
import json
import os
import sys
import tempfile

import numpy as np
import onnx
import torch

from umcvae import skeleton
from umcvae.bank_entries import compact_entries
from umcvae.bank_map import with_bank_map, write_bank_map
from umcvae.cli import command
from umcvae.io_utils import atomic_write_bytes, atomic_write_json, sha256_file
from umcvae.model import length_tensor, model_from_checkpoint
from umcvae.model_index import MODELS_DIR, ROWS, models_dir_of, write_index
from umcvae.onnx_feeds import decoder_feeds
from umcvae.motion import MOTION_STEPS

DECODER_FILE = "decoder.onnx"
BANK_FILE = "film_bank.bin"
MANIFEST_FILE = "manifest.json"
PARITY_LENGTHS = (40, 60, 120)
PARITY_BATCHES = (1, 8)
PARITY_TOLERANCE = 1e-4
GRAPH_INPUTS = ("z", "gamma", "beta")
FLOAT16_TOLERANCE_M = 1e-3  # joint positions may move at most 1 mm when the bank is float16

DATA_CREDIT = ("Bandai Namco Research Inc., Bandai-Namco-Research-Motiondataset, CC BY-NC 4.0 "
               "(https://github.com/BandaiNamcoResearchInc/Bandai-Namco-Research-Motiondataset)")
BODY_CREDIT = ("Body mesh: MakeHuman / MPFB2 base mesh (CC0 1.0) via the anny package (NAVER, "
               "code Apache-2.0), re-rigged to SMPL's 24 joints by umcvae.body.build")


class ScheduledDecoder(torch.nn.Module):
    """The exported graph: z [B, D], gamma and beta as per-frame schedules [B, T, D] -> motion
    [B, T, 147] on one plain clock t = 0..T-1 (T is gamma's second axis): a clip repeats one row,
    a sequence's schedule moves from segment to segment, both in one pass."""

    def __init__(self, decoder: torch.nn.Module):
        super().__init__()
        self.decoder = decoder

    def forward(self, z: torch.Tensor, gamma: torch.Tensor, beta: torch.Tensor) -> torch.Tensor:
        return self.decoder(z, gamma, beta, None)


def decoder_onnx_bytes(decoder: torch.nn.Module, latent_dim: int) -> bytes:
    """The decoder as ONNX (TorchScript exporter, opset 17; B and T dynamic), canonical bytes."""
    decoder.eval()
    frames = 60
    args = (torch.zeros(1, latent_dim), torch.ones(1, frames, latent_dim), torch.zeros(1, frames, latent_dim))
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, DECODER_FILE)
        torch.onnx.export(
            ScheduledDecoder(decoder), args, path, dynamo=False, opset_version=17,
            input_names=list(GRAPH_INPUTS), output_names=["motion"],
            dynamic_axes={"z": {0: "B"}, "gamma": {0: "B", 1: "T"}, "beta": {0: "B", 1: "T"},
                          "motion": {0: "B", 1: "T"}},
        )
        model = onnx.load(path)
    # Drop what varies between runs or machines, so a re-export gives the same bytes.
    model.producer_version = ""
    model.doc_string = "UM-CVAE temporal decoder (FiLM + latent reinforcement inside)"
    onnx.checker.check_model(model)
    return model.SerializeToString(deterministic=True)


def check_parity(decoder: torch.nn.Module, onnx_bytes: bytes, latent_dim: int, seed: int = 0) -> float:
    """Max |torch - onnxruntime| over T in PARITY_LENGTHS, B in PARITY_BATCHES, for one (gamma, beta)
    row per sample (torch's clip path) and for a schedule that changes every frame (a sequence);
    raises above tolerance."""
    import onnxruntime as ort
    session = ort.InferenceSession(onnx_bytes, providers=["CPUExecutionProvider"])
    gen = torch.Generator().manual_seed(seed)
    worst = 0.0
    for frames in PARITY_LENGTHS:
        for batch in PARITY_BATCHES:
            z = torch.randn(batch, latent_dim, generator=gen)
            gamma = 1 + 0.3 * torch.randn(batch, latent_dim, generator=gen)
            beta = 0.3 * torch.randn(batch, latent_dim, generator=gen)
            # and a schedule moving between that row and another over the clip
            ramp = torch.linspace(0, 1, frames)[None, :, None]
            g2 = gamma[:, None] + ramp * 0.3 * torch.randn(batch, 1, latent_dim, generator=gen)
            b2 = beta[:, None] + ramp * 0.3 * torch.randn(batch, 1, latent_dim, generator=gen)
            for g, b in ((gamma, beta), (g2, b2)):
                with torch.no_grad():
                    ref = decoder(z, g, b, length_tensor(frames)).numpy()
                out = session.run(["motion"], decoder_feeds(z.numpy(), g.numpy(), b.numpy(), frames))[0]
                if out.shape != (batch, frames, skeleton.POSE_CHANNELS):
                    raise RuntimeError(f"ONNX decoder gave shape {out.shape} for B={batch}, T={frames}")
                worst = max(worst, float(np.abs(out - ref).max()))
    if worst > PARITY_TOLERANCE:
        raise RuntimeError(f"ONNX decoder differs from torch by {worst:.2e} > {PARITY_TOLERANCE}")
    return worst


def choose_bank_dtype(decoder, film: np.ndarray, joints_fn, latent_dim: int, frames: int = 60) -> tuple[str, float]:
    """float16 if decoding with the rounded bank moves no joint by more than 1 mm, else float32."""
    gen = torch.Generator().manual_seed(1)
    rows = film[np.linspace(0, len(film) - 1, num=min(len(film), 32)).astype(int)]
    z = torch.randn(len(rows), latent_dim, generator=gen)
    full = torch.as_tensor(rows, dtype=torch.float32)
    half = torch.as_tensor(rows.astype(np.float16).astype(np.float32))
    with torch.no_grad():
        a = decoder(z, full[:, :latent_dim], full[:, latent_dim:], length_tensor(frames))
        b = decoder(z, half[:, :latent_dim], half[:, latent_dim:], length_tensor(frames))
    err = float(np.linalg.norm(joints_fn(a.numpy()) - joints_fn(b.numpy()), axis=-1).max())
    return ("float16" if err <= FLOAT16_TOLERANCE_M else "float32"), err


def bank_bytes_rows(data: bytes, dtype: str, shape) -> np.ndarray:
    """film_bank.bin's bytes as the float32 rows the page decodes."""
    return np.frombuffer(data, dtype="<f2" if dtype == "float16" else "<f4").astype(np.float32).reshape(shape)


def load_bank(path: str) -> dict:
    """umcvae.bank.load_bank (keys checked there), plus the finite [N, 2 * latent] check."""
    from umcvae.bank import load_bank as read_bank
    bank = read_bank(path)
    if bank["film"].ndim != 2 or not np.isfinite(bank["film"]).all():
        raise ValueError(f"{path}: 'film' must be a finite [N, 2*latent] array, got {bank['film'].shape}")
    return bank


def pretty(name: str) -> str:
    return name.replace("-", " ").replace("_", " ").capitalize()


def build_manifest(ckpt: dict, cfg, bank: dict, bank_dtype: str, rest_joints: np.ndarray,
                   body_file: str, metrics, files: dict) -> dict:
    action_names = [str(a) for a in bank["action_names"]]
    style_names = [str(s) for s in bank["style_names"]]
    return {
        "schema": "umcvae-manifest/1",
        "fps": int(ckpt.get("fps", skeleton.DEFAULT_FPS)),
        "actions": [{"id": i, "name": n, "label": pretty(n)} for i, n in enumerate(action_names)],
        "styles": [{"id": i, "name": n, "label": pretty(n)} for i, n in enumerate(style_names)],
        "skeleton": {"joints": list(skeleton.SMPL_JOINTS), "parents": list(skeleton.SMPL_PARENTS),
                     "rest_joints_m": np.round(rest_joints.astype(np.float64), 6).tolist()},
        "pose": {
            "channels": skeleton.POSE_CHANNELS,
            "layout": "24 x 6D joint rotation (joint-major, SMPL order), then root translation (3)",
            "rot6d": skeleton.ROT6D,
            "rot6d_detail": "first two columns of the 3x3 rotation matrix, first column first: R00 R10 R20 R01 R11 R21",
            "rotation_frame": "local to the parent joint; rest = T-pose with world-aligned joint frames",
            "translation": {"units": "m", "axes": "Y up, +Z forward, +X the body's left",
                            "origin": "X and Z relative to frame 0; Y relative to the rest pelvis height"},
        },
        "decoder": {
            "file": DECODER_FILE, "opset": 17,
            "inputs": {"z": {"dtype": "float32", "shape": ["B", cfg.latent_dim]},
                       "gamma": {"dtype": "float32", "shape": ["B", "T", cfg.latent_dim],
                                 "detail": "per-frame schedule: one row per output frame (a clip repeats one row)"},
                       "beta": {"dtype": "float32", "shape": ["B", "T", cfg.latent_dim]}},
            "output": {"name": "motion", "dtype": "float32", "shape": ["B", "T", skeleton.POSE_CHANNELS],
                       "detail": "every frame on one clock t = 0..T-1, the root's X/Z relative to frame 0"},
            "latent_dim": cfg.latent_dim, "length_range": [16, 200], "train_length": int(cfg.window_frames),
            "train_lengths": [int(cfg.window_frames)] * 2,
        },
        "film_bank": {
            "file": BANK_FILE, "dtype": bank_dtype, "count": int(len(bank["film"])),
            "dim": int(bank["film"].shape[1]),
            "layout": "row-major [count, dim], little-endian; each row: gamma (latent_dim) then beta (latent_dim)",
            "entries": compact_entries(bank["action"], bank["style"], bank["clip"], bank["window_start"]),
        },
        "motion_steps": [dict(step) for step in MOTION_STEPS],  # what runs after the decoder (umcvae.motion)
        "body": {"file": body_file, "license": "CC0-1.0", "credit": BODY_CREDIT},
        "model": {"config": cfg.to_dict(), "checkpoint_sha256": ckpt["_sha256"],
                  "train_minutes": ckpt.get("train_minutes"), "steps": ckpt.get("steps"),
                  "final_losses": ckpt.get("final_losses"), "trained": bool(ckpt.get("steps"))},
        "data": {"name": ckpt.get("dataset") or ckpt["config"]["train"]["dataset_name"],
                 "source": "Bandai Namco Research Motion Dataset (dataset-2), retargeted to SMPL-24",
                 "license": "CC BY-NC 4.0", "credit": DATA_CREDIT, "non_commercial": True,
                 "notice": "The trained model inherits the data's licence: non-commercial use only."},
        # the length table stays in metrics.json: the page reads only decoder.held_frames from it
        "metrics": {k: v for k, v in metrics.items() if k != "long_clips"} if metrics else metrics,
        "files": files,
    }


def export(checkpoint: str, bank_path: str | None, out: str, body_file: str = "body.glb",
           long_clips: str | None = None) -> dict:
    """bank_path None: a model without FiLM, its action biases as the bank (umcvae.rows).
    long_clips: a `python -m umcvae.evaluate.long_clips --json` result; when it is of this decoder
    (its sha256), the manifest's decoder.held_frames says how long its clips hold (the page offers
    clips up to the longer of that and its training windows)."""
    from umcvae.motion_joints import JointsFromPoses
    from umcvae.rows import action_bias_bank
    model, ckpt = model_from_checkpoint(checkpoint)
    # every input checked before the minutes of the ONNX export
    bank = load_bank(bank_path) if bank_path is not None else action_bias_bank(model, ckpt)
    ckpt["_sha256"] = sha256_file(checkpoint)
    cfg = model.cfg
    decoder = model.decoder.eval()
    onnx_bytes = decoder_onnx_bytes(decoder, cfg.latent_dim)
    worst = check_parity(decoder, onnx_bytes, cfg.latent_dim)
    body_path = os.path.join(out, body_file)
    joints_fn = JointsFromPoses(body_path)
    bank_dtype, f16_err = choose_bank_dtype(decoder, bank["film"], joints_fn, cfg.latent_dim)
    bank_bytes = bank["film"].astype("<f2" if bank_dtype == "float16" else "<f4").tobytes(order="C")
    metrics_path = os.path.join(out, "metrics.json")
    metrics = json.load(open(metrics_path)) if os.path.exists(metrics_path) else None

    atomic_write_bytes(os.path.join(out, DECODER_FILE), onnx_bytes)
    atomic_write_bytes(os.path.join(out, BANK_FILE), bank_bytes)
    files = {}
    for name in (DECODER_FILE, BANK_FILE, body_file):
        p = os.path.join(out, name)
        files[name] = {"bytes": os.path.getsize(p), "sha256": sha256_file(p)}
    manifest = build_manifest(ckpt, cfg, bank, bank_dtype, joints_fn.rest_joints, body_file, metrics, files)
    if long_clips and os.path.exists(long_clips):
        from umcvae.evaluate.long_clips import held_frames
        held = held_frames(json.load(open(long_clips)), files[DECODER_FILE]["sha256"])
        if held is not None:
            manifest["decoder"]["held_frames"] = held
    # the bank as a map for the page's "see inside" view, of the rows as the page reads them
    manifest = with_bank_map(manifest, *write_bank_map(out, bank_bytes_rows(bank_bytes, bank_dtype, bank["film"].shape)))
    atomic_write_json(os.path.join(out, MANIFEST_FILE), manifest)
    return {"parity_max_abs": worst, "bank_dtype": bank_dtype, "float16_joint_error_m": f16_err,
            "decoder_bytes": len(onnx_bytes), "bank_bytes": len(bank_bytes), "bank_count": len(bank["film"])}


@command
def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--checkpoint", default="export/checkpoints/umcvae_bandai10.pt")
    p.add_argument("--bank", default="export/checkpoints/film_bank_bandai10.npz")
    p.add_argument("--out", default=MODELS_DIR, help="the models folder (a row goes into its sub-folder NAME)")
    p.add_argument("--row", choices=ROWS, help="export an equal-budget row of the evaluation instead of the shipped model")
    p.add_argument("--long-clips", default="docs/long_clips.json",
                   help="the shipped model's long-clip result: decoder.held_frames when it is of this decoder")
    args = p.parse_args(argv)
    if args.row:
        from umcvae.rows import row_sources
        try:
            checkpoint, bank = row_sources(args.row)
        except FileNotFoundError as e:
            print(f"error: {e}", file=sys.stderr)
            return 2
        out = os.path.join(args.out, args.row)
    else:
        checkpoint, bank, out = args.checkpoint, args.bank, args.out
        for path in (checkpoint, bank):
            if not os.path.exists(path):
                print(f"error: {path}: no such file (train with `python -m umcvae.train`, then build the bank "
                      f"with `python -m umcvae.bank`)", file=sys.stderr)
                return 2
    models_dir = models_dir_of(out)
    if os.path.normpath(out) != os.path.normpath(models_dir):
        from umcvae.rows import prepare_sub_folder
        prepare_sub_folder(out, models_dir, with_metrics=bool(args.row))
    report = export(checkpoint, bank, out, long_clips=None if args.row else args.long_clips)
    report["index"] = write_index(models_dir)
    print(json.dumps(report, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
