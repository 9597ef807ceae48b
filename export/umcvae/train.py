"""Train UM-CVAE (paper 3.2): L = l_pr * L_pr + l_vr * L_vr + l_kl * L_kl.

    python -m umcvae.train --config export/configs/bandai10.json [--name NAME] [--resume] [--minutes M]
    torchrun --nproc_per_node N -m umcvae.train --config ...      (DDP + DistributedSampler, gloo)
    python -m umcvae.train --release runs/bandai10 --out export/checkpoints/umcvae_bandai10.pt
    python -m umcvae.train --release OLD_RELEASE.pt --out NEW.pt     (an older release, as float16)

Writes runs/<name>/: train.jsonl (one line of losses per log interval), checkpoint.pt (atomic,
every few minutes and at the end: model, optimizer, step, sampler position, every RNG state)
with config.json beside it, and final.json. `--resume` continues from checkpoint.pt and draws
the same next batch with the same noise, so the next-step loss equals the uninterrupted run's.
An existing run is never replaced without `--overwrite`, and `--resume` refuses another train
config or dataset without `--allow-config-change` (train_utils.run_dir).
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import os
import sys
import time

import numpy as np
import torch
import torch.distributed as dist
from tqdm import tqdm

from umcvae.cli import command
from umcvae.cores import usable_cores
from umcvae.errors import InputError
from umcvae.io_utils import atomic_torch_save, atomic_write_json, load_checkpoint, sha256_file
from umcvae.model import UMCVAE, count_parameters, model_config_of
from umcvae.train_utils.config import REPO_ROOT, Config, TrainConfig, load_config, repo_path
from umcvae.train_utils.losses import compute_losses
from umcvae.train_utils.run_dir import check_resume, prepare_run_dir, truncate_log
from umcvae.train_utils.run_state import release_dict, rng_state, seed_everything, set_rng_state, write_release
from umcvae.train_utils.schedule import learning_rate, plan_steps

# --------------------------------------------------------------------------------------------
# Training loop
# --------------------------------------------------------------------------------------------
class Trainer:
    def __init__(self, cfg: Config, run_dir: str, resume: bool = False, quiet: bool = False,
                 overwrite: bool = False, allow_config_change: bool = False):
        from umcvae.train_utils.data import VertexLossBody, load_body, load_clips
        from umcvae.train_utils.windows import WindowBatches

        self.cfg, self.run_dir, self.quiet = cfg, run_dir, quiet
        tc = cfg.train
        self.distributed = int(os.environ.get("WORLD_SIZE", "1")) > 1
        if self.distributed and not dist.is_initialized():
            dist.init_process_group("gloo")
        self.rank = dist.get_rank() if self.distributed else 0
        self.world = dist.get_world_size() if self.distributed else 1
        prepare_run_dir(run_dir, resume, overwrite, clean=self.rank == 0)  # before minutes of loading
        self.allow_config_change, self.config_changes = allow_config_change, []
        threads = tc.num_threads or usable_cores()
        torch.set_num_threads(max(1, threads // self.world))
        seed_everything(tc.seed + self.rank)

        if not tc.dataset:
            raise ValueError(f"config {cfg.name!r}: train.dataset is required: the path of a prepared dataset "
                             "(data/NAME.npz, made by python -m umcvae.data.prepare)")
        self.clips = load_clips(repo_path(tc.dataset), "train", mirror=tc.mirror)
        self.dataset_sha256 = sha256_file(repo_path(tc.dataset)) if self.rank == 0 else None
        if len(self.clips.action_names) != cfg.model.num_actions:
            raise ValueError(f"model.num_actions = {cfg.model.num_actions} but the dataset has "
                             f"{len(self.clips.action_names)} actions")
        names = list(self.clips.action_names)
        unknown = sorted(set(tc.action_repeats) - set(names))
        if unknown:
            raise ValueError(f"train.action_repeats names {unknown}, not actions of {tc.dataset} ({names})")
        repeats = np.array([tc.action_repeats.get(n, 1) for n in names], np.int64)
        window = cfg.model.window_frames
        if tc.prior_decode_frames and (tc.prior_decode_frames % window or tc.prior_decode_frames < window):
            raise ValueError(f"train.prior_decode_frames must be 0 or a multiple of model.window_frames ({window}), "
                             f"got {tc.prior_decode_frames}")
        if tc.prior_decode_frames > window and tc.prior_loss != "spectrum":
            raise ValueError("train.prior_decode_frames scores the frames past the window with the phase-blind "
                             "prior-z loss: it needs train.prior_loss \"spectrum\"")
        self.batches = WindowBatches(self.clips, window, tc.batch_size, tc.seed,
                                     mirror=tc.mirror, canonical=tc.canonical_windows,
                                     num_replicas=self.world, rank=self.rank, fixed_windows=tc.fixed_windows,
                                     repeats=repeats, continuation_frames=max(tc.prior_decode_frames - window, 0),
                                     overhang=tc.window_overhang)
        self.vertex_body = None
        if tc.body and tc.lambda_vertex > 0:
            self.vertex_body = VertexLossBody(load_body(repo_path(tc.body)), tc.vertex_subset, tc.seed)
            self.vertex_body.requires_grad_(False)

        torch.manual_seed(tc.seed)  # same initial weights on every rank
        self.model = UMCVAE(cfg.model)
        self.net = self.model
        if self.distributed:
            self.net = torch.nn.parallel.DistributedDataParallel(self.model)
        self.optimizer = torch.optim.AdamW(self.model.parameters(), lr=tc.lr, weight_decay=tc.weight_decay)
        self.adversary, self.adversary_optimizer = None, None
        if tc.lambda_agnostic > 0:
            from umcvae.train_utils.adversary import LatentActionAdversary
            self.adversary = LatentActionAdversary(cfg.model.latent_dim, cfg.model.num_actions)
            self.adversary_optimizer = torch.optim.AdamW(self.adversary.parameters(), lr=tc.lr)
        self.step, self.epoch, self.batch_index = 0, 0, 0
        self.elapsed_s, self.planned_steps, self.seconds_per_step = 0.0, None, None
        self.last_losses = None
        self.carried = None  # the previous batch's final GRU states (train.carried_state_rate)
        if resume:
            self.restore(os.path.join(run_dir, "checkpoint.pt"))
            if self.rank == 0:
                truncate_log(run_dir, self.step)

    # -- state ---------------------------------------------------------------------------------
    def state(self) -> dict:
        return {"config": self.cfg.to_dict(), "model": self.model.state_dict(),
                "optimizer": self.optimizer.state_dict(), "step": self.step, "epoch": self.epoch,
                "batch_index": self.batch_index, "elapsed_s": self.elapsed_s,
                "planned_steps": self.planned_steps, "seconds_per_step": self.seconds_per_step,
                "rng": rng_state(), "last_losses": self.last_losses, "fps": 20,
                "dataset_sha256": self.dataset_sha256, "train_clips": len(self.clips),
                **({"config_changes": self.config_changes} if self.config_changes else {}),
                "action_names": self.clips.action_names, "style_names": self.clips.style_names,
                **({"carried": self.carried} if self.carried is not None else {}),
                **({"adversary": self.adversary.state_dict(), "adversary_optimizer": self.adversary_optimizer.state_dict()}
                   if self.adversary is not None else {})}

    def restore(self, path: str, fresh_adversary: bool = False, allow_config_change: bool | None = None) -> None:
        """Restore a run from its checkpoint; fresh_adversary: a checkpoint trained without
        lambda_agnostic starts this run's action classifier from its initial weights;
        allow_config_change: continue under another train config or dataset (recorded in the
        checkpoint's config_changes) instead of refusing (default: the Trainer's)."""
        s = load_checkpoint(path, "a training run checkpoint (--resume continues runs/<name>/checkpoint.pt)",
                            keys=("config", "model", "optimizer", "step", "epoch", "batch_index", "rng"))
        if model_config_of(s).to_dict() != self.cfg.model.to_dict():
            raise InputError(path, "was trained with another model config than --config gives (--resume needs the same)")
        allow = self.allow_config_change if allow_config_change is None else allow_config_change
        changes = check_resume(path, s, dataclasses.asdict(self.cfg.train), dataclasses.asdict(TrainConfig()),
                               self.dataset_sha256, allow)
        self.config_changes = list(s.get("config_changes", [])) + ([{"at_step": s["step"], "changes": changes}]
                                                                   if changes else [])
        self.model.load_state_dict(s["model"])
        self.optimizer.load_state_dict(s["optimizer"])
        self.step, self.epoch, self.batch_index = s["step"], s["epoch"], s["batch_index"]
        self.elapsed_s, self.planned_steps = s["elapsed_s"], s["planned_steps"]
        self.seconds_per_step, self.last_losses = s["seconds_per_step"], s["last_losses"]
        self.carried = s.get("carried")
        if self.adversary is not None and "adversary" in s:
            self.adversary.load_state_dict(s["adversary"])
            self.adversary_optimizer.load_state_dict(s["adversary_optimizer"])
        elif self.adversary is not None and not fresh_adversary:
            raise ValueError(f"--resume: {path} was trained without lambda_agnostic")
        if self.world == 1:
            set_rng_state(s["rng"])
        else:  # each rank's own noise stream, deterministic from the step
            seed_everything(self.cfg.train.seed + 7919 * self.rank + self.step)

    def save(self) -> None:
        if self.rank != 0:
            return
        atomic_write_json(os.path.join(self.run_dir, "config.json"), self.cfg.to_dict())
        atomic_torch_save(self.state(), os.path.join(self.run_dir, "checkpoint.pt"))

    def log(self, record: dict) -> None:
        if self.rank != 0:
            return
        with open(os.path.join(self.run_dir, "train.jsonl"), "a") as f:
            f.write(json.dumps(record) + "\n")

    # -- one step ------------------------------------------------------------------------------
    def next_batch(self):
        if self.batch_index >= self.batches.batches_per_epoch:
            self.epoch, self.batch_index = self.epoch + 1, 0
        motion, action, _, valid = self.batches.batch(self.epoch, self.batch_index)
        self.batch_index += 1
        return motion, action, valid

    def carried_batch(self, batch: int) -> tuple[torch.Tensor, torch.Tensor]:
        """(state, weight) for train.carried_state_rate: the previous batch's final GRU states,
        each window given another's (rolled by one), weight w ~ U(0, 1) for the chosen windows and
        0 for the rest (and for all of them while there is no previous batch of this size)."""
        dec = self.model.decoder
        weight = torch.rand(batch) * (torch.rand(batch) < self.cfg.train.carried_state_rate)
        last = self.carried
        if last is None or last.shape[1] != batch:
            last = torch.zeros(dec.state_shape[0], batch, dec.state_shape[1])
            weight = torch.zeros(batch)
        return last.roll(1, dims=1), weight

    def train_step(self) -> dict:
        tc = self.cfg.train
        self.net.train()
        motion, action, valid = self.next_batch()
        lr = learning_rate(self.step, self.planned_steps or tc.max_steps, tc)
        optimizers = [o for o in (self.optimizer, self.adversary_optimizer) if o is not None]
        for o in optimizers:
            for g in o.param_groups:
                g["lr"] = lr
        # the first train.autoencoder_steps: a plain autoencoder (pose L2 only), the setting in which
        # the decoder learns to read the steps' phase from z (docs/experiments.md, "Limb dynamics")
        plain = self.step < tc.autoencoder_steps
        carried = None if plain or tc.carried_state_rate == 0 else self.carried_batch(len(motion))
        next_frames = tc.continuation_l2 if self.step >= tc.continuation_from else 0
        out = self.net(motion, action, 0.0 if plain else tc.prior_z_rate, carried,
                       prior_frames=tc.prior_decode_frames, next_frames=next_frames)
        if carried is not None:
            self.carried = out["state"].detach()
        losses = compute_losses(out, motion, dataclasses.replace(tc, lambda_kl=0.0) if plain else tc,
                                None if plain else self.vertex_body, valid)
        backward = losses["total"]
        if self.adversary is not None and not plain:
            adv = self.adversary.losses(out["mu"], action)
            backward = backward + tc.lambda_agnostic * adv["agnostic"] + adv["adversary"]
            losses.update(adv)
        for o in optimizers:
            o.zero_grad(set_to_none=True)
        backward.backward()
        if tc.grad_clip > 0:
            torch.nn.utils.clip_grad_norm_(self.model.parameters(), tc.grad_clip)
        for o in optimizers:
            o.step()
        self.step += 1
        rec = {k: float(v.detach()) for k, v in losses.items()}
        rec["lr"] = lr
        return rec

    # -- the loop ------------------------------------------------------------------------------
    def fit(self, max_wall_s: float | None = None, stop_at_step: int | None = None,
            stop_below_pose: float | None = None) -> dict:
        """Train to the planned step count or the time budget; max_wall_s / stop_at_step /
        stop_below_pose end this session early (tests: a simulated kill, an overfit target)."""
        tc = self.cfg.train
        if self.planned_steps is None and tc.minutes is None:
            self.planned_steps = tc.max_steps
        t_start = time.perf_counter()
        last_ckpt = t_start
        t_last = t_start
        session_start_elapsed = self.elapsed_s
        bar = tqdm(total=self.planned_steps or tc.max_steps, initial=self.step, disable=self.quiet or self.rank != 0,
                   mininterval=1.0 if sys.stderr.isatty() else 15.0, dynamic_ncols=True, desc=self.cfg.name)
        acc, n_acc = {}, 0
        calib_t0, calib_step0 = 0.0, 0
        replan_t0, replan_step0 = self.elapsed_s, self.step
        while True:
            target = self.planned_steps or tc.max_steps
            if self.step >= target:
                break
            if tc.minutes is not None and self.elapsed_s >= tc.minutes * 60:
                break
            if max_wall_s is not None and time.perf_counter() - t_start >= max_wall_s:
                break
            if stop_at_step is not None and self.step >= stop_at_step:
                break
            rec = self.train_step()
            now = time.perf_counter()
            self.elapsed_s = session_start_elapsed + (now - t_start)
            if self.planned_steps is None:
                # time the steps after a short warm-up (the first ones are slow: allocation,
                # page faults), then plan what the rest of the budget buys at that rate
                if self.step == min(10, tc.calibration_steps // 2):
                    calib_t0, calib_step0 = self.elapsed_s, self.step
                elif self.step >= tc.calibration_steps:
                    self.seconds_per_step = (self.elapsed_s - calib_t0) / (self.step - calib_step0)
                    self.planned_steps = plan_steps(tc, self.seconds_per_step, self.step, self.elapsed_s)
                    bar.total = self.planned_steps
                    replan_t0, replan_step0 = self.elapsed_s, self.step
            elif tc.minutes is not None and self.step - replan_step0 >= tc.replan_every:
                # the machine is shared: re-fit the schedule's length to the recent rate
                self.seconds_per_step = (self.elapsed_s - replan_t0) / (self.step - replan_step0)
                self.planned_steps = plan_steps(tc, self.seconds_per_step, self.step, self.elapsed_s)
                bar.total = self.planned_steps
                replan_t0, replan_step0 = self.elapsed_s, self.step
            if stop_below_pose is not None and rec["pose"] <= stop_below_pose:
                self.last_losses, acc, n_acc = rec, {}, 0
                break
            for k, v in rec.items():
                acc[k] = acc.get(k, 0.0) + v
            n_acc += 1
            bar.update(1)
            if self.step % tc.log_every == 0 or self.step == (self.planned_steps or tc.max_steps):
                mean = {k: v / n_acc for k, v in acc.items()}
                self.last_losses = {k: round(v, 6) for k, v in mean.items()}
                self.log({"step": self.step, "epoch": self.epoch, "elapsed_s": round(self.elapsed_s, 1),
                          "s_per_step": round((now - t_last) / n_acc, 4), **self.last_losses})
                bar.set_postfix({k: f"{mean[k]:.4g}" for k in ("total", "pose", "vertex", "kl") if k in mean})
                acc, n_acc, t_last = {}, 0, now
            if now - last_ckpt >= tc.checkpoint_minutes * 60:
                self.save()
                last_ckpt = now
        bar.close()
        if n_acc:
            self.last_losses = {k: round(v / n_acc, 6) for k, v in acc.items()}
        self.save()
        summary = {"name": self.cfg.name, "steps": self.step, "planned_steps": self.planned_steps,
                   "train_minutes": round(self.elapsed_s / 60, 2), "final_losses": self.last_losses,
                   "parameters": count_parameters(self.model), "world_size": self.world,
                   **({"config_changes": self.config_changes} if self.config_changes else {})}
        if self.rank == 0:
            atomic_write_json(os.path.join(self.run_dir, "final.json"), summary)
            done = self.step >= (self.planned_steps or tc.max_steps) or (
                tc.minutes is not None and self.elapsed_s >= tc.minutes * 60)
            if tc.release_checkpoint and done:
                atomic_torch_save(release_dict(self.state()), repo_path(tc.release_checkpoint))
        return summary


@command
def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--config", help="JSON config (export/configs/*.json)")
    p.add_argument("--name", help="run name: runs/<name>/ (default: the config's name)")
    p.add_argument("--resume", action="store_true", help="continue runs/<name>/checkpoint.pt")
    p.add_argument("--overwrite", action="store_true", help="start runs/<name>/ afresh, deleting the run it holds")
    p.add_argument("--allow-config-change", action="store_true",
                   help="with --resume: continue under another train config or dataset (recorded in the checkpoint)")
    p.add_argument("--minutes", type=float, help="wall-clock budget (overrides train.minutes)")
    p.add_argument("--runs", default=os.path.join(REPO_ROOT, "runs"), help="folder of runs")
    p.add_argument("--release", metavar="RUN_DIR", help="write a weights-only float16 checkpoint of RUN_DIR (or of an older release file)")
    p.add_argument("--out", help="with --release: output .pt path")
    p.add_argument("--decoder-only", action="store_true",
                   help="with --release: keep only what an evaluation row decodes with (no encoders: build its bank first)")
    args = p.parse_args(argv)
    if args.release:
        if not args.out:
            p.error("--release needs --out")
        rel = write_release(args.release, args.out, decoder=args.decoder_only)
        print(json.dumps({k: rel[k] for k in ("steps", "train_minutes", "final_losses", "dataset")}))
        return 0
    if not args.config:
        p.error("--config is required")
    cfg = load_config(args.config)
    if args.name:
        cfg.name = args.name
    if args.minutes is not None:
        cfg.train = dataclasses.replace(cfg.train, minutes=args.minutes)
    trainer = Trainer(cfg, os.path.join(args.runs, cfg.name), resume=args.resume, overwrite=args.overwrite,
                      allow_config_change=args.allow_config_change)
    summary = trainer.fit()
    if trainer.rank == 0:
        print(json.dumps(summary))
    if trainer.distributed:
        dist.destroy_process_group()
    return 0


if __name__ == "__main__":
    sys.exit(main())
