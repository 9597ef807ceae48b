"""`python -m umcvae.diagnose RUNG`: the diagnostic ladder for limb dynamics (run before long training).

Each rung trains the project's UMCVAE as a plain autoencoder (pose L2 only: no KL, no adversary, no
prior-z windows, no vertex loss) on the training clips of two probe actions, one of the legs and
one of the hands (umcvae.data.action_kinds.LADDER_ACTIONS), on one thread, and prints the limb
speed of the reconstructions divided by the real one (`umcvae.evaluate.limb_speed`'s formula, each
action's limb: the ankles or the wrists) every --report-every
steps, as JSON lines, then a summary line.

    memorise     the same 48 windows every step (the first 64 frames of 48 clips), scored on them:
                 can the decoder represent the dynamics at all?   target >= 0.9 within 10 min
    autoencode   random crops of the training clips, scored on 48 held-out windows (test split):
                 can encoder and decoder learn them from the real training setting?   >= 0.8, 30 min

`--model '{"decoder_residual": true}'` overrides ModelConfig fields (the paper's decoder is the
default). `--probe` adds, at each report, the per-module gradient norms and how much of the probe
windows' temporal spectrum a ridge regression from z recovers (R^2 of the real and imaginary parts
of the 1-4 Hz bins of the ankle and wrist channels): whether z carries the phase of a step or a swing.
    generate CKPT  the full CVAE (a release or run checkpoint) on every action: 16 training windows per
                 action, decoded from z ~ N(0, I) with each window's FiLM parameters (the bank's path:
                 "prior") and from z = mu of the window ("recon");
                 each action's limb speed (ankles for locomotion, wrists otherwise) and steps per second
                 as ratios to the real windows (umcvae.evaluate.dynamics), in seconds: a check during
                 training. The full measure is `python -m umcvae.evaluate` (its dynamics table).
    terms CKPT   from a plain autoencoder's training checkpoint, train on with one or more of the
                 recipe's terms added and compare `generate` before and after (umcvae.diagnose_terms)
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time

import numpy as np
import torch

from umcvae.cli import command
from umcvae.diagnose_generate import generate_rung
from umcvae.data.action_kinds import LADDER_ACTIONS, limb_of
from umcvae.evaluate.limb_speed import LIMBS, limb_speed
from umcvae.model import ModelConfig, UMCVAE
from umcvae.train_utils.windows import canonicalize

RUNGS = {"memorise": 0.9, "autoencode": 0.8}
# the probe actions and the limb each is scored by (umcvae.data.action_kinds)
ACTIONS = {name: limb_of(name) for name in LADDER_ACTIONS}
WINDOW = 64


class LadderData:
    """The two actions' clips: random training crops and 48 fixed probe windows (of those two
    actions); with every_action, the crops come from the clips of every action."""

    def __init__(self, path: str, rung: str, seed: int = 0, every_action: bool = False):
        d = np.load(path, allow_pickle=False)
        self.names = [str(n) for n in d["action_names"]]
        missing = [a for a in ACTIONS if a not in self.names]
        if missing:
            raise ValueError(f"{path}: the ladder needs the actions {missing}; the dataset has {self.names}")
        keep = [self.names.index(a) for a in ACTIONS]
        self.frames = torch.from_numpy(d["frames"])
        self.start, self.length, self.action = d["clip_start"], d["clip_length"], d["action"]
        train = np.where((d["split"] == 0) & np.isin(self.action, keep))[0]
        probe_pool = train if rung == "memorise" else np.where((d["split"] != 0) & np.isin(self.action, keep))[0]
        self.train = np.where(d["split"] == 0)[0] if every_action else train
        self.rng = np.random.default_rng(seed)
        pick = np.random.default_rng(1).choice(probe_pool, min(48, len(probe_pool)), replace=False)
        self.probe = self.windows(pick, random_offsets=False)

    def windows(self, idx: np.ndarray, random_offsets: bool):
        length = self.length[idx]
        off = np.zeros(len(idx), np.int64)
        if random_offsets:
            off = (self.rng.random(len(idx)) * np.maximum(length - WINDOW + 1, 1)).astype(np.int64)
        t = np.minimum(off[:, None] + np.arange(WINDOW), length[:, None] - 1)
        rows = torch.from_numpy(self.start[idx][:, None] + t)
        return canonicalize(self.frames[rows]), torch.from_numpy(self.action[idx]).long()

    def batch(self, batch_size: int):
        return self.windows(self.rng.choice(self.train, batch_size), random_offsets=True)


def speed_ratios(real_joints: np.ndarray, recon_joints: np.ndarray, actions: np.ndarray, names) -> dict:
    """{"<action>:<limb>": recon / real mean limb speed, ...} over the probe windows of each action."""
    out = {}
    for action, limb in ACTIONS.items():
        m = actions == names.index(action)
        real = limb_speed(real_joints[m], LIMBS[limb]).mean()
        out[f"{action}:{limb}"] = round(float(limb_speed(recon_joints[m], LIMBS[limb]).mean() / real), 3)
    return out


def spectrum_targets(joints: np.ndarray, fps: float = 20.0) -> np.ndarray:
    """[N, T, 24, 3] -> [N, F]: real and imaginary parts of the 1-4 Hz DFT bins of the ankles' and
    wrists' positions relative to the pelvis (the phase and size of a step or a swing)."""
    idx = [7, 8, 20, 21]  # SMPL left/right ankle, left/right wrist
    rel = joints[:, :, idx] - joints[:, :, :1]
    spec = np.fft.rfft(rel - rel.mean(1, keepdims=True), axis=1)
    hz = np.fft.rfftfreq(joints.shape[1], 1.0 / fps)
    band = spec[:, (hz >= 1.0) & (hz <= 4.0)]
    return np.concatenate([band.real, band.imag], axis=-1).reshape(len(joints), -1)


def ridge_r2(x: np.ndarray, y: np.ndarray, alpha: float = 1.0) -> float:
    """Leave-one-out R^2 of a ridge regression x -> y (closed form), averaged over y's columns."""
    x = (x - x.mean(0)) / (x.std(0) + 1e-6)
    y = y - y.mean(0)
    k = x @ x.T
    h = k @ np.linalg.inv(k + alpha * len(x) * np.eye(len(x)))  # hat matrix of the kernel form
    resid = (y - h @ y) / (1 - np.diag(h))[:, None]
    return float(1 - (resid ** 2).sum() / max((y ** 2).sum(), 1e-12))


def gradient_norms(model: UMCVAE) -> dict:
    groups = {"aage": model.action_agnostic_encoder, "decoder_input": None, "decoder_grus": None,
              "decoder_out": model.decoder.to_pose}
    dec = model.decoder
    norms = {}
    for name, mod in groups.items():
        params = (list(dec.z_to_input.parameters()) + list(dec.time_to_input.parameters())
                  + (list(dec.input_mlp.parameters()) if dec.input_mlp is not None else [])) if name == "decoder_input" \
            else [p for g in dec.grus for p in g.parameters()] if name == "decoder_grus" else list(mod.parameters())
        sq = sum(float(p.grad.pow(2).sum()) for p in params if p.grad is not None)
        norms[name] = round(sq ** 0.5, 5)
    return norms


def run(rung: str, model_overrides: dict, minutes: float, max_steps: int, lr: float, batch_size: int,
        report_every: int, probe: bool, data_path: str, body_path: str, seed: int = 0, emit=print,
        every_action: bool = False) -> dict:
    """Train one rung; emit(JSON line) per report; -> the final report with "passed"."""
    from umcvae.motion_joints import JointsFromPoses
    torch.set_num_threads(1)
    torch.manual_seed(seed)
    data = LadderData(data_path, rung, seed, every_action)
    joints = JointsFromPoses(body_path)
    probe_x, probe_a = data.probe
    real_joints = joints(probe_x.numpy())
    targets = spectrum_targets(real_joints) if probe else None
    model = UMCVAE(ModelConfig(num_actions=len(data.names), **model_overrides))
    opt = torch.optim.AdamW(model.parameters(), lr=lr, weight_decay=0.0)
    t0, step, grads, report = time.perf_counter(), 0, None, {}

    def evaluate() -> dict:
        model.eval()
        with torch.no_grad():
            out = model(probe_x, probe_a)
        model.train()
        rec = out["recon"].numpy()
        row = {"rung": rung, "step": step, "seconds": round(time.perf_counter() - t0, 1),
               "pose_mse": round(float(((rec - probe_x.numpy()) ** 2).mean()), 5),
               **speed_ratios(real_joints, joints(rec), probe_a.numpy(), data.names)}
        if probe:
            row["z_phase_r2"] = round(ridge_r2(out["mu"].numpy(), targets), 3)
            row["grad_norms"] = grads
        return row

    while True:
        done = step >= max_steps or time.perf_counter() - t0 >= minutes * 60
        if step % report_every == 0 or done:
            report = evaluate()
            emit(json.dumps(report))
        if done:
            break
        x, a = data.probe if rung == "memorise" else data.batch(batch_size)
        loss = ((model(x, a)["recon"] - x) ** 2).mean()
        opt.zero_grad(set_to_none=True)
        loss.backward()
        if probe and (step + 1) % report_every == 0:
            grads = gradient_norms(model)
        torch.nn.utils.clip_grad_norm_(model.parameters(), 1.0)
        opt.step()
        step += 1
    ratios = [report[f"{a}:{limb}"] for a, limb in ACTIONS.items()]
    report["passed"] = bool(min(ratios) >= RUNGS[rung])
    return report


@command
def main(argv=None) -> int:
    import sys as _sys
    argv = list(_sys.argv[1:] if argv is None else argv)
    if argv[:1] == ["terms"]:
        from umcvae.diagnose_terms import main as terms_main
        return terms_main(argv[1:])
    if argv[:1] == ["generate"]:
        g = argparse.ArgumentParser(prog="python -m umcvae.diagnose generate")
        g.add_argument("checkpoint")
        g.add_argument("--data", default="data/bandai10.npz")
        g.add_argument("--body", default="public/models/body.glb")
        g.add_argument("--per-action", type=int, default=16)
        a = g.parse_args(argv[1:])
        print(json.dumps(generate_rung(a.checkpoint, a.data, a.body, a.per_action)))
        return 0
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("rung", choices=sorted(RUNGS))
    p.add_argument("--model", default="{}", help="JSON object of ModelConfig overrides")
    p.add_argument("--minutes", type=float, default=None, help="time budget (default: 10 memorise, 30 autoencode)")
    p.add_argument("--steps", type=int, default=100000)
    p.add_argument("--lr", type=float, default=1e-3)
    p.add_argument("--batch-size", type=int, default=32)
    p.add_argument("--report-every", type=int, default=100)
    p.add_argument("--probe", action="store_true", help="gradient norms and the z -> spectrum probe")
    p.add_argument("--seed", type=int, default=0, help="initial weights and crops (the probe windows stay the same)")
    p.add_argument("--every-action", action="store_true",
                   help="autoencode: train on crops of every action's clips (still scored on the two probe actions)")
    p.add_argument("--data", default="data/bandai10.npz")
    p.add_argument("--body", default="public/models/body.glb")
    args = p.parse_args(argv)
    try:
        overrides = json.loads(args.model)
        if not isinstance(overrides, dict):
            raise ValueError("expected a JSON object")
    except ValueError as e:
        p.error(f"--model: {e}")
    minutes = args.minutes if args.minutes is not None else {"memorise": 10.0, "autoencode": 30.0}[args.rung]
    if not os.path.exists(args.data):
        print(f"error: {args.data}: no such dataset (run python -m umcvae.data.prepare)", file=sys.stderr)
        return 2
    final = run(args.rung, overrides, minutes, args.steps, args.lr, args.batch_size, args.report_every,
                args.probe, args.data, args.body, seed=args.seed, every_action=args.every_action)
    print(json.dumps({"summary": args.rung, "passed": final["passed"], "model": overrides}))
    return 0 if final["passed"] else 1


if __name__ == "__main__":
    raise SystemExit(main())
