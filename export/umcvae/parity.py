"""Golden decoder inputs and torch outputs for the parity tests (issue 5, section 2).

`python -m umcvae.parity [--checkpoint export/checkpoints/umcvae_bandai10.pt] [--out tests/fixtures/parity]`

Writes little-endian float32 files `<name>.{z,gamma,beta,motion}.f32` for T in {40, 60, 120} and
B in {1, 8} (z ~ N(0, I), gamma and beta [B, D] from random locomotion entries of the FiLM bank, so
that the foot lock engages; the graph takes them as per-frame schedules, the row on every frame),
`<name>.foot_lock_root.f32` (the root translation [B, T, 3] of that motion after umcvae.foot_lock
with the manifest's settings), and `index.json` listing them; `sequence.json` describes one more
golden, a three-segment sequence (B = 2) decoded in one pass from its per-frame FiLM schedule and
smoothed at the seams (umcvae.seam_smoothing): `sequence.{z,rows,motion,smoothed}.f32`. pytest
checks onnxruntime (Python) against them and Vitest checks onnxruntime-web (Node, wasm),
web/body/footLock.ts and the sequence decode against the same files; rerun after every re-export.
"""
import argparse
import json
import os

import numpy as np
import torch

from umcvae.cli import command
from umcvae.export import PARITY_BATCHES, PARITY_LENGTHS
from umcvae.io_utils import atomic_write_bytes, atomic_write_json, sha256_file
from umcvae.evaluate.dynamics import LOCOMOTION
from umcvae.evaluate.sequence_ops import schedule
from umcvae.foot_lock import lock_feet
from umcvae.model import length_tensor, model_from_checkpoint
from umcvae.motion_joints import JointsFromPoses
from umcvae.skeleton import TRANSLATION_SLICE
from umcvae.seam_smoothing import SEAM_SMOOTHING, smooth_seams


def write_parity_fixtures(checkpoint: str, out: str, decoder_onnx: str, body: str = "public/models/body.glb",
                          seed: int = 7, bank: str = "export/checkpoints/film_bank_bandai10.npz") -> list:
    model, _ = model_from_checkpoint(checkpoint)
    dim = model.cfg.latent_dim
    gen = torch.Generator().manual_seed(seed)
    # FiLM rows of the bank's locomotion entries: motions the page decodes, whose feet the lock holds
    # (random gamma and beta gave motions whose feet never touched the floor)
    entries = np.load(bank, allow_pickle=False)
    names = [str(n) for n in entries["action_names"]]
    steps = torch.from_numpy(np.flatnonzero(np.isin(entries["action"], [names.index(a) for a in LOCOMOTION])))
    film = torch.from_numpy(entries["film"].astype(np.float32))
    index = []
    cases = [(f"b{b}_t{t}", b, t) for t in PARITY_LENGTHS for b in PARITY_BATCHES]
    for name, batch, frames in cases:
        z = torch.randn(batch, dim, generator=gen)
        rows = film[steps[torch.randint(len(steps), (batch,), generator=gen)]]
        gamma, beta = rows[:, :dim].contiguous(), rows[:, dim:].contiguous()
        with torch.no_grad():
            motion = model.decoder(z, gamma, beta, length_tensor(frames))
        entry = {"name": name, "B": batch, "T": frames}
        tensors = (("z", z), ("gamma", gamma), ("beta", beta), ("motion", motion))
        for key, tensor in tensors:
            file = f"{name}.{key}.f32"
            atomic_write_bytes(os.path.join(out, file), tensor.numpy().astype("<f4").tobytes())
            entry[key] = file
        index.append(entry)
    joints_fn = JointsFromPoses(body)
    for entry in index:
        entry["decoder_sha256"] = sha256_file(decoder_onnx)
        # the foot lock's golden (web/body/footLock.ts against umcvae.foot_lock): the locked root
        motion = np.fromfile(os.path.join(out, entry["motion"]), dtype="<f4").reshape(entry["B"], entry["T"], -1)
        locked, _ = lock_feet(motion, joints_fn(motion))
        entry["foot_lock_root"] = file = f"{entry['name']}.foot_lock_root.f32"
        atomic_write_bytes(os.path.join(out, file), locked[..., TRANSLATION_SLICE].astype("<f4").tobytes())
    atomic_write_json(os.path.join(out, "index.json"), index)
    write_sequence_fixture(model.decoder, film[steps].numpy(), out, decoder_onnx, gen)
    return index


SEQUENCE = {"frames": [30, 30, 20], "transition": 8, "easing": "linear"}


def write_sequence_fixture(decoder, rows_pool: np.ndarray, out: str, decoder_onnx: str, gen: torch.Generator) -> dict:
    """The sequence's golden: z [2, D], each segment's FiLM row [2, 3, 2D] (bank rows), the motion
    [2, T, 147] decoded in one pass from their per-frame schedule (as the page's decoder returns it),
    and that motion smoothed at the seams (umcvae.seam_smoothing, as the page's decodeSequence
    returns it)."""
    frames, transition, easing = SEQUENCE["frames"], SEQUENCE["transition"], SEQUENCE["easing"]
    dim = rows_pool.shape[1] // 2
    z = torch.randn(2, dim, generator=gen).numpy()
    rows = rows_pool[torch.randint(len(rows_pool), (2, len(frames)), generator=gen).numpy()].astype(np.float32)
    film = torch.from_numpy(np.stack([schedule(r, frames, transition, easing) for r in rows]))
    with torch.no_grad():
        motion = decoder(torch.from_numpy(z), film[..., :dim], film[..., dim:], None).numpy()
    smoothed = smooth_seams(motion, frames)
    entry = {**SEQUENCE, "B": 2, "T": int(sum(frames)), "seam_smoothing": SEAM_SMOOTHING,
             "decoder_sha256": sha256_file(decoder_onnx)}
    for key, tensor in (("z", z), ("rows", rows), ("motion", motion), ("smoothed", smoothed)):
        entry[key] = file = f"sequence.{key}.f32"
        atomic_write_bytes(os.path.join(out, file), np.ascontiguousarray(tensor).astype("<f4").tobytes())
    atomic_write_json(os.path.join(out, "sequence.json"), entry)
    return entry


@command
def main(argv=None) -> int:
    p = argparse.ArgumentParser(description="write decoder parity fixtures")
    p.add_argument("--checkpoint", default="export/checkpoints/umcvae_bandai10.pt")
    p.add_argument("--decoder", default="public/models/decoder.onnx")
    p.add_argument("--out", default="tests/fixtures/parity")
    args = p.parse_args(argv)
    cases = write_parity_fixtures(args.checkpoint, args.out, args.decoder)
    print(json.dumps({"cases": [c["name"] for c in cases], "out": args.out}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
