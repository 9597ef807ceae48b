"""Train the recognition model on real training windows of random length (40-120 frames), so
that it also serves the variable-length figure. Deterministic for a given seed.

`python -m umcvae.evaluate.train_recognizer [--data data/bandai10.npz] [--out export/checkpoints/recognizer_bandai10.pt]`
"""
import argparse
import json
import time

import numpy as np
import torch

from umcvae.cli import command
from umcvae.evaluate.protocol import joints_of_every_frame
from umcvae.evaluate.recognizer import ActionRecognizer, RecognizerConfig, extract, save_recognizer
from umcvae.evaluate.windows import real_window_joints


def train_recognizer(real, joints_fn, num_classes: int, steps: int = 3000, batch: int = 64,
                     lengths=(40, 120), lr: float = 1e-3, seed: int = 0, extra=None, log=print) -> ActionRecognizer:
    """real: protocol.RealData; extra: optional (poses [N, T, 147], labels [N]) added to training."""
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    model = ActionRecognizer(RecognizerConfig(num_classes=num_classes))
    opt = torch.optim.Adam(model.parameters(), lr=lr)
    sched = torch.optim.lr_scheduler.CosineAnnealingLR(opt, steps)
    t0 = time.time()
    every_frame = joints_of_every_frame(real, joints_fn)
    extra_joints = None if extra is None else joints_fn(extra[0])
    for step in range(steps):
        length = int(rng.integers(lengths[0] // 4, lengths[1] // 4 + 1)) * 4
        clips = rng.choice(real.train, size=batch)
        joints = real_window_joints(every_frame, real.frames, real.clip_start, real.clip_length, clips, length, rng)
        labels = real.action[clips]
        if extra is not None and rng.random() < len(extra[1]) / (len(extra[1]) + len(real.train)):
            pick = rng.integers(0, len(extra[1]), size=batch)
            joints, labels = extra_joints[pick], extra[1][pick]
        joints = torch.as_tensor(joints, dtype=torch.float32)
        logits, _ = model(joints)
        loss = torch.nn.functional.cross_entropy(logits, torch.as_tensor(labels))
        opt.zero_grad()
        loss.backward()
        opt.step()
        sched.step()
        if step % 250 == 0 or step == steps - 1:
            log(json.dumps({"step": step, "loss": round(loss.item(), 4), "seconds": round(time.time() - t0, 1)}))
    model.eval()
    return model


def test_accuracy(model, real, joints_fn, length: int = 64, seed: int = 123) -> float:
    rng = np.random.default_rng(seed)
    joints = real_window_joints(joints_of_every_frame(real, joints_fn), real.frames, real.clip_start,
                                real.clip_length, real.test, length, rng)
    logits, _ = extract(model, joints)
    return float((logits.argmax(1) == real.action[real.test]).mean())


@command
def main(argv=None) -> int:
    from umcvae.evaluate.data import load_real
    from umcvae.motion_joints import JointsFromPoses
    p = argparse.ArgumentParser(description="train the action recognizer on real data")
    p.add_argument("--data", default="data/bandai10.npz")
    p.add_argument("--body", default="public/models/body.glb")
    p.add_argument("--out", default="export/checkpoints/recognizer_bandai10.pt")
    p.add_argument("--steps", type=int, default=3000)
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args(argv)
    torch.set_num_threads(max(1, torch.get_num_threads()))
    real, names = load_real(args.data)
    joints_fn = JointsFromPoses(args.body)
    t0 = time.time()
    model = train_recognizer(real, joints_fn, len(names), steps=args.steps, seed=args.seed)
    acc = test_accuracy(model, real, joints_fn)
    save_recognizer(model, args.out, {"acc_real_test": acc, "action_names": names, "steps": args.steps,
                                      "data": args.data, "train_seconds": round(time.time() - t0, 1)})
    print(json.dumps({"acc_real_test": acc, "out": args.out}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
