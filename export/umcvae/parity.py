"""Golden decoder inputs and torch outputs for the parity tests (issue 5, section 2).

`python -m umcvae.parity [--checkpoint export/checkpoints/umcvae_bandai10.pt] [--out tests/fixtures/parity]`

Writes little-endian float32 files `<name>.{z,gamma,beta,motion}.f32` for T in {40, 60, 120} and
B in {1, 8} (z ~ N(0, I), gamma and beta [B, D] from random locomotion entries of the FiLM bank, so
that the foot lock engages; the graph takes them as per-frame schedules, the row on every frame),
`<name>.foot_lock_root.f32` (the root translation [B, T, 3] of that motion after the foot lock
step alone, umcvae.motion.foot_lock, with the manifest's settings), and `index.json` listing them;
`sequence.json` describes one more golden, a three-segment sequence (B = 2) decoded in one pass from
its per-frame FiLM schedule and smoothed at the seams (the seam smoothing step alone,
umcvae.motion.seam_smoothing): `sequence.{z,rows,motion,smoothed}.f32`. `motion_run.json` is the
end-to-end golden of the motion unit: umcvae.motion.run with every step of the manifest on, applied
to one clip case's motion and to the sequence's: `motion_run.{clip,sequence}.f32`. pytest checks
onnxruntime (Python) against them and Vitest checks onnxruntime-web (Node, wasm), each step of
web/motion/ and its `run` against the same files; rerun after every re-export.
"""
import argparse
import json
import os

import numpy as np
import torch

from umcvae.cli import command
from umcvae.data.action_kinds import kind_of
from umcvae.export import PARITY_BATCHES, PARITY_LENGTHS
from umcvae.io_utils import atomic_write_bytes, atomic_write_json, sha256_file
from umcvae.model import length_tensor, model_from_checkpoint
from umcvae.motion import MOTION_STEPS, MotionRequest, run, step_settings
from umcvae.motion_joints import JointsFromPoses
from umcvae.schedule import schedule
from umcvae.skeleton import TRANSLATION_SLICE


def write_parity_fixtures(checkpoint: str, out: str, decoder_onnx: str, bank: str,
                          body: str = "public/models/body.glb", seed: int = 7) -> list:
    model, _ = model_from_checkpoint(checkpoint)
    dim = model.cfg.latent_dim
    gen = torch.Generator().manual_seed(seed)
    # FiLM rows of the bank's locomotion entries: motions the page decodes, whose feet the lock holds
    # (random gamma and beta gave motions whose feet never touched the floor)
    entries = np.load(bank, allow_pickle=False)
    names = [str(n) for n in entries["action_names"]]
    steps = torch.from_numpy(np.flatnonzero(np.isin(entries["action"], [i for i, n in enumerate(names) if kind_of(n) == "locomotion"])))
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
        # the foot lock's golden (web/motion/footLock.ts against umcvae.motion.foot_lock): the locked root
        motion = np.fromfile(os.path.join(out, entry["motion"]), dtype="<f4").reshape(entry["B"], entry["T"], -1)
        locked, _ = run(motion, MotionRequest(), only("foot_lock"), joints_fn)
        entry["foot_lock_root"] = file = f"{entry['name']}.foot_lock_root.f32"
        atomic_write_bytes(os.path.join(out, file), locked[..., TRANSLATION_SLICE].astype("<f4").tobytes())
    atomic_write_json(os.path.join(out, "index.json"), index)
    sequence = write_sequence_fixture(model.decoder, film[steps].numpy(), out, decoder_onnx, gen)
    write_motion_run_fixture(out, index, sequence, joints_fn)
    return index


def only(name: str) -> list:
    """The manifest's motion steps with only the step called `name`: a per-step golden."""
    return [step_settings(MOTION_STEPS, name)]


SEQUENCE = {"frames": [30, 30, 20], "transition": 8, "easing": "linear"}


def write_sequence_fixture(decoder, rows_pool: np.ndarray, out: str, decoder_onnx: str, gen: torch.Generator) -> dict:
    """The sequence's golden: z [2, D], each segment's FiLM row [2, 3, 2D] (bank rows), the motion
    [2, T, 147] decoded in one pass from their per-frame schedule (as the page's decoder returns it),
    and that motion smoothed at the seams (the seam smoothing step alone)."""
    frames, transition, easing = SEQUENCE["frames"], SEQUENCE["transition"], SEQUENCE["easing"]
    dim = rows_pool.shape[1] // 2
    z = torch.randn(2, dim, generator=gen).numpy()
    rows = rows_pool[torch.randint(len(rows_pool), (2, len(frames)), generator=gen).numpy()].astype(np.float32)
    film = torch.from_numpy(np.stack([schedule(r, frames, transition, easing) for r in rows]))
    with torch.no_grad():
        motion = decoder(torch.from_numpy(z), film[..., :dim], film[..., dim:], None).numpy()
    smoothed, _ = run(motion, MotionRequest(segments=tuple(frames)), only("seam_smoothing"), None)
    entry = {**SEQUENCE, "B": 2, "T": int(sum(frames)), "seam_smoothing": only("seam_smoothing")[0],
             "decoder_sha256": sha256_file(decoder_onnx)}
    for key, tensor in (("z", z), ("rows", rows), ("motion", motion), ("smoothed", smoothed)):
        entry[key] = file = f"sequence.{key}.f32"
        atomic_write_bytes(os.path.join(out, file), np.ascontiguousarray(tensor).astype("<f4").tobytes())
    atomic_write_json(os.path.join(out, "sequence.json"), entry)
    return entry


MOTION_RUN_CLIP = "b8_t60"


def write_motion_run_fixture(out: str, index: list, sequence: dict, joints_fn) -> dict:
    """The motion unit's end-to-end golden: umcvae.motion.run with every step the export writes, on
    the decoded motion of the clip case MOTION_RUN_CLIP and of the sequence (foot lock on)."""
    load = lambda e: np.fromfile(os.path.join(out, e["motion"]), dtype="<f4").reshape(e["B"], e["T"], -1)  # noqa: E731
    clip = next(e for e in index if e["name"] == MOTION_RUN_CLIP)
    entry = {"motion_steps": [dict(step) for step in MOTION_STEPS], "fps": MotionRequest().fps,
             "decoder_sha256": clip["decoder_sha256"]}
    for key, case, segments in (("clip", clip, None), ("sequence", sequence, tuple(sequence["frames"]))):
        motion, _ = run(load(case), MotionRequest(segments=segments), MOTION_STEPS, joints_fn)
        entry[key] = {"motion": case["motion"], "B": case["B"], "T": case["T"], "segments": segments,
                      "out": (file := f"motion_run.{key}.f32")}
        atomic_write_bytes(os.path.join(out, file), motion.astype("<f4").tobytes())
    atomic_write_json(os.path.join(out, "motion_run.json"), entry)
    return entry


@command
def main(argv=None) -> int:
    p = argparse.ArgumentParser(description="write decoder parity fixtures")
    p.add_argument("--checkpoint", default="export/checkpoints/umcvae_bandai10.pt")
    p.add_argument("--decoder", default="public/models/decoder.onnx")
    p.add_argument("--bank", default="export/checkpoints/film_bank_bandai10.npz")
    p.add_argument("--out", default="tests/fixtures/parity")
    args = p.parse_args(argv)
    cases = write_parity_fixtures(args.checkpoint, args.out, args.decoder, args.bank)
    print(json.dumps({"cases": [c["name"] for c in cases], "out": args.out}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
