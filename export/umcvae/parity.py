"""Golden decoder inputs and torch outputs for the parity tests (issue 5, section 2).

`python -m umcvae.parity [--checkpoint export/checkpoints/umcvae_bandai10.pt] [--out tests/fixtures/parity]`

Writes little-endian float32 files `<name>.{z,gamma,beta,motion}.f32` for T in {40, 60, 120} and
B in {1, 8} (z ~ N(0, I), gamma and beta from random locomotion entries of the FiLM bank, so that the
foot lock engages), one case more whose decoder clock restarts halfway (`<name>.clock.f32`, a two-segment
sequence's clock: umcvae.evaluate.sequence_ops.segment_clock), `<name>.foot_lock_root.f32` (the root translation [B, T, 3] of that motion after
umcvae.foot_lock with the manifest's settings), for the case with a clock `<name>.root_continued.f32` (the root's
6D rotation and translation [B, T, 9] after umcvae.root_continuation), and `index.json` listing them;
`sequence.json` describes one more golden, a three-segment sequence (B = 2) decoded piece by piece with
the state refresh and its root continued (umcvae.state_refresh), and smoothed at the seams
(umcvae.seam_smoothing): `sequence.{z,rows,clock,motion,smoothed}.f32`. pytest checks
onnxruntime (Python) against them and Vitest checks onnxruntime-web (Node, wasm) and
web/body/footLock.ts against the same files; rerun after every re-export.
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
from umcvae.evaluate.sequence_ops import schedule, segment_clock
from umcvae.foot_lock import lock_feet
from umcvae.model import length_tensor, model_from_checkpoint
from umcvae.motion_joints import JointsFromPoses
from umcvae.root_continuation import continue_root
from umcvae.skeleton import TRANSLATION_SLICE
from umcvae.seam_smoothing import SEAM_SMOOTHING, smooth_seams
from umcvae.state_refresh import STATE_REFRESH, refreshed_pass, torch_step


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
    cases = [(f"b{b}_t{t}", b, t, None) for t in PARITY_LENGTHS for b in PARITY_BATCHES]
    cases.append(("b1_t120_clock", 1, 120, torch.from_numpy(segment_clock([60, 60], 12, "smooth"))))
    for name, batch, frames, clock in cases:
        z = torch.randn(batch, dim, generator=gen)
        rows = film[steps[torch.randint(len(steps), (batch,), generator=gen)]]
        gamma, beta = rows[:, :dim].contiguous(), rows[:, dim:].contiguous()
        with torch.no_grad():
            motion = model.decoder(z, gamma, beta, length_tensor(frames), clock)
        entry = {"name": name, "B": batch, "T": frames}
        tensors = (("z", z), ("gamma", gamma), ("beta", beta), ("motion", motion))
        for key, tensor in tensors + ((("clock", clock),) if clock is not None else ()):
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
        if "clock" in entry:  # the root continuation's golden (web/generator/rootContinuation.ts): root 6D, translation
            clock = np.fromfile(os.path.join(out, entry["clock"]), dtype="<f4").reshape(entry["T"], 3)
            carried = continue_root(motion, clock)
            entry["root_continued"] = file = f"{entry['name']}.root_continued.f32"
            root = np.concatenate((carried[..., 0:6], carried[..., TRANSLATION_SLICE]), axis=-1)
            atomic_write_bytes(os.path.join(out, file), root.astype("<f4").tobytes())
    atomic_write_json(os.path.join(out, "index.json"), index)
    write_sequence_fixture(model.decoder, film[steps].numpy(), out, decoder_onnx, gen)
    return index


SEQUENCE = {"frames": [30, 30, 20], "transition": 8, "easing": "linear"}


def write_sequence_fixture(decoder, rows_pool: np.ndarray, out: str, decoder_onnx: str, gen: torch.Generator) -> dict:
    """The state refresh's golden: z [2, D], each segment's FiLM row [2, 3, 2D] (bank rows), the
    segments' clock [T, 3] and the motion [2, T, 147] of umcvae.state_refresh with the shipped
    fraction, its root continued (as the page's decodeRefreshed returns it), and that motion smoothed
    at the seams (umcvae.seam_smoothing, as the page's decodeSequence returns it)."""
    frames, transition, easing = SEQUENCE["frames"], SEQUENCE["transition"], SEQUENCE["easing"]
    dim = rows_pool.shape[1] // 2
    z = torch.randn(2, dim, generator=gen).numpy()
    rows = rows_pool[torch.randint(len(rows_pool), (2, len(frames)), generator=gen).numpy()].astype(np.float32)
    film = np.stack([schedule(r, frames, transition, easing) for r in rows])
    clock = segment_clock(frames, transition, easing)
    raw = refreshed_pass(torch_step(decoder), z, rows, film, clock, frames, transition,
                         decoder.state_shape, STATE_REFRESH["fraction"])
    motion = continue_root(raw, clock)
    smoothed = smooth_seams(motion, frames)
    entry = {**SEQUENCE, "B": 2, "T": int(sum(frames)), "fraction": STATE_REFRESH["fraction"],
             "seam_smoothing": SEAM_SMOOTHING, "decoder_sha256": sha256_file(decoder_onnx)}
    for key, tensor in (("z", z), ("rows", rows), ("clock", clock), ("motion", motion), ("smoothed", smoothed)):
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
