"""The full evaluation as independent tasks, run on a pool of single-thread worker processes.

Why processes: on 2 cores the decoder's GRUs, forward kinematics and the recognizer make poor use of
a second thread (measured on a 2-core CPU: onnxruntime's decoder takes 13.6 s per repetition on one
thread and 8.2 s on two; forward kinematics runs on one thread anyway). Two workers of one thread
finish a repetition in 17.0 s each, side by side: 8.5 s a repetition against 11.0 s for one process
on two threads.

A task is one repetition of every row (so a worker cuts and encodes that repetition's real windows
once), one checkpoint of the compliance table, one length of the variable-length figure, one
recognizer of the augmentation figure, or the latent-space figure. Every random draw is keyed by the
task's own seeds, so the numbers do not depend on the number of workers or on the order in which
tasks finish.
"""
from __future__ import annotations

import json
import multiprocessing
import os
import time
from dataclasses import dataclass

import numpy as np

# Rough costs in seconds on one thread of a 2-core machine, to hand out the longest tasks first.
COST = {"aug": 400.0, "rep": 95.0, "compliance": 80.0, "latent": 12.0, "varlen": 20.0}


@dataclass(frozen=True)
class Settings:
    data: str
    models: str
    recognizer: str
    ablations: str
    checkpoint: str
    length: int
    aug_steps: int
    quick: bool
    threads: int  # per process


def subset(real, per_class: int, rng):
    """Keep at most per_class train clips (and per_class // 2 test clips) of each action (--quick)."""
    def pick(clips, n):
        keep = []
        for a in np.unique(real.action[clips]):
            members = clips[real.action[clips] == a]
            keep.extend(rng.choice(members, size=min(n, len(members)), replace=False))
        return np.sort(np.array(keep))
    real.train, real.test = pick(real.train, per_class), pick(real.test, max(2, per_class // 2))
    return real


class Context:
    """What every task reads: the real data, the recognizer, forward kinematics, the generators."""

    def __init__(self, settings: Settings):
        import torch

        from umcvae.evaluate.data import load_real
        from umcvae.evaluate.recognizer import load_recognizer
        from umcvae.motion_joints import JointsFromPoses
        torch.set_num_threads(settings.threads)
        self.settings = settings
        self.real, self.names = load_real(settings.data)
        if settings.quick:
            self.real = subset(self.real, 12, np.random.default_rng(0))
        self.recognizer, self.rec_blob = load_recognizer(settings.recognizer)
        self.joints_fn = JointsFromPoses(os.path.join(settings.models, "body.glb"))
        self._generators = {}

    def generator(self, name: str):
        """"real" -> None; "umcvae" -> the ONNX decoder + bank the page loads, its motion through the
        manifest's motion steps as the page's; "umcvae_no_lock" -> the same with the page's foot lock
        off; else an ablation checkpoint."""
        if name == "real":
            return None
        if name not in self._generators:
            from umcvae.evaluate.generators import PageMotion, TorchGenerator
            if name in ("umcvae", "umcvae_no_lock"):
                decoder = self._decoder()
                self._generators[name] = PageMotion(decoder, self.joints_fn, decoder.manifest.get("motion_steps", []),
                                                    decoder.manifest["fps"], foot_lock=name == "umcvae")
            else:
                ckpt, bank = ablation_files(self.settings.ablations, name)
                self._generators[name] = TorchGenerator(ckpt, bank if os.path.exists(bank) else None)
        return self._generators[name]

    def _decoder(self):
        """The exported decoder the page runs (one session for both of its rows)."""
        if "decoder" not in self._generators:
            from umcvae.evaluate.generators import OnnxGenerator
            self._generators["decoder"] = OnnxGenerator(self.settings.models, threads=self.settings.threads)
        return self._generators["decoder"]


def ablation_files(folder: str, name: str) -> tuple[str, str]:
    return os.path.join(folder, f"{name}.pt"), os.path.join(folder, f"{name}_bank.npz")


def run_task(ctx: Context, task: tuple):
    """One task -> its result (see the module docstring for the kinds)."""
    kind, *params = task
    s = ctx.settings
    if kind == "rep":
        from umcvae.evaluate.protocol import evaluate_rep
        rep, rows = params
        out, seconds = {}, {}
        for name in rows:
            t = time.time()
            out[name] = evaluate_rep(ctx.generator(name), ctx.real, ctx.recognizer, ctx.joints_fn, rep, s.length)
            seconds[name] = time.time() - t
        return {"rows": out, "seconds": seconds}
    if kind == "compliance":
        from umcvae.evaluate.compliance import compliance
        return compliance(params[0], ctx.real, ctx.recognizer, ctx.joints_fn, s.length)
    if kind == "varlen":
        from umcvae.evaluate.figures import variable_length_point
        return variable_length_point(ctx.generator("umcvae"), ctx.real, ctx.recognizer, ctx.joints_fn, params[0])
    if kind == "aug":
        from umcvae.evaluate.figures import augmentation_accuracy, augmentation_count
        with_generated = params[0]
        acc = augmentation_accuracy(ctx.generator("umcvae"), ctx.real, ctx.joints_fn, len(ctx.names), s.aug_steps,
                                    with_generated)
        return {"acc": acc, "generated": augmentation_count(ctx.real, len(ctx.names)) if with_generated else 0}
    if kind == "latent":
        from umcvae.evaluate.figures import latent_space
        from umcvae.model import model_from_checkpoint
        model, _ = model_from_checkpoint(s.checkpoint)
        return latent_space(model, ctx.real, ctx.names, params[0])
    raise ValueError(f"unknown evaluation task {task!r}")


_WORKER: Context | None = None


def _init_worker(settings: Settings) -> None:
    global _WORKER
    _WORKER = Context(settings)


def _run_in_worker(task: tuple):
    t = time.time()
    return task, run_task(_WORKER, task), time.time() - t


def task_label(task: tuple) -> str:
    kind, *params = task
    return " ".join([kind] + [str(p) for p in params if not isinstance(p, tuple)])


def run_tasks(tasks: list[tuple], settings: Settings, workers: int, log=print) -> dict:
    """-> {task: result}. workers <= 1: in this process, in order; else a pool of `workers`
    processes (spawned: no threads are inherited), the costliest kinds first."""
    order = sorted(tasks, key=lambda t: -COST.get(t[0], 1.0))
    results, t0 = {}, time.time()

    def done(task, result, seconds):
        results[task] = result
        log(json.dumps({"task": task_label(task), "seconds": round(seconds, 1), "done": f"{len(results)}/{len(order)}",
                        "elapsed": round(time.time() - t0, 1)}), flush=True)

    if workers <= 1:
        ctx = Context(settings)
        for task in order:
            t = time.time()
            done(task, run_task(ctx, task), time.time() - t)
        return results
    pool_ctx = multiprocessing.get_context("spawn")
    with pool_ctx.Pool(workers, initializer=_init_worker, initargs=(settings,)) as pool:
        for task, result, seconds in pool.imap_unordered(_run_in_worker, order, chunksize=1):
            done(task, result, seconds)
    return results
