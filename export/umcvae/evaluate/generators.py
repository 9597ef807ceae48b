"""Motion generators under evaluation: the exported ONNX decoder + FiLM bank (what the page runs)
and torch checkpoints (the equal-budget ablation rows)."""
import json
import os

import numpy as np

from umcvae.bank_entries import expand_entries
from umcvae.cores import usable_cores
from umcvae.onnx_feeds import decoder_feeds
from umcvae.skeleton import POSE_CHANNELS


def bank_rows_for(actions: np.ndarray, bank_action: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Paper 3.1: for each requested action, a bank entry of that action drawn at random."""
    rows = np.empty(len(actions), dtype=np.int64)
    for a in np.unique(actions):
        members = np.flatnonzero(bank_action == a)
        if len(members) == 0:
            raise ValueError(f"the FiLM bank has no entry for action {a}")
        mask = actions == a
        rows[mask] = rng.choice(members, size=int(mask.sum()))
    return rows


class BankGenerator:
    """Paper 3.1 sampling shared by both decoders: z ~ N(0, I), a random bank entry per action.

    Subclasses set self.film [N, 2D], self.bank_action [N], self.latent_dim and implement
    decode(z [B, D], film [B, 2D], length) -> [B, length, 147].
    """

    def generate(self, actions: np.ndarray, length: int, rng: np.random.Generator) -> np.ndarray:
        """actions [N] -> motions [N, length, 147]."""
        rows = bank_rows_for(actions, self.bank_action, rng)
        z = rng.standard_normal((len(actions), self.latent_dim)).astype(np.float32)
        return self.decode(z, self.film[rows], length)


class OnnxGenerator(BankGenerator):
    """Decodes with public/models/decoder.onnx and the film_bank.bin the manifest describes."""

    def __init__(self, models_dir: str, batch: int = 64, threads: int | None = None):
        """threads: onnxruntime's intra-op threads (default: every core)."""
        import onnxruntime as ort
        with open(os.path.join(models_dir, "manifest.json")) as f:
            self.manifest = json.load(f)
        bank = self.manifest["film_bank"]
        dtype = {"float16": "<f2", "float32": "<f4"}[bank["dtype"]]
        raw = np.fromfile(os.path.join(models_dir, bank["file"]), dtype=dtype)
        if raw.size != bank["count"] * bank["dim"]:
            raise ValueError(f"{bank['file']}: {raw.size} values, manifest says {bank['count']} x {bank['dim']}")
        self.film = raw.reshape(bank["count"], bank["dim"]).astype(np.float32)
        self.bank_action = np.array([e["action"] for e in expand_entries(bank["entries"], bank["count"])])
        self.latent_dim = self.manifest["decoder"]["latent_dim"]
        opts = ort.SessionOptions()
        opts.intra_op_num_threads = threads or usable_cores()
        self.session = ort.InferenceSession(os.path.join(models_dir, self.manifest["decoder"]["file"]), opts,
                                            providers=["CPUExecutionProvider"])
        self.batch = batch

    def decode(self, z: np.ndarray, film: np.ndarray, length: int) -> np.ndarray:
        """z [B, D], film [B, 2D] (one row per clip) or [B, T, 2D] (a schedule) -> [B, length, 147]."""
        out = []
        for i in range(0, len(z), self.batch):
            zz, ff = z[i:i + self.batch], film[i:i + self.batch]
            out.append(self.session.run(["motion"], decoder_feeds(
                zz, ff[..., :self.latent_dim], ff[..., self.latent_dim:], length))[0])
        return np.concatenate(out)


class TorchGenerator(BankGenerator):
    """A checkpoint's decoder with a FiLM bank built in memory (ablation rows)."""

    def __init__(self, checkpoint: str, bank_path: str | None = None, batch: int = 64, bank_later: bool = False):
        """bank_later: the caller sets self.film and self.bank_action itself (umcvae.evaluate.bank_choices)."""
        import torch

        from umcvae.model import model_from_checkpoint
        self.torch = torch
        self.model, self.ckpt = model_from_checkpoint(checkpoint)
        self.latent_dim = self.model.cfg.latent_dim
        self.batch = batch
        if bank_later:
            return
        if self.model.cfg.uses_aawe:
            if bank_path is None:
                raise ValueError(f"{checkpoint}: a FiLM model needs a bank (python -m umcvae.bank)")
            from umcvae.bank import load_bank
            bank = load_bank(bank_path)
            self.film, self.bank_action = bank["film"].astype(np.float32), bank["action"]
        else:  # ACTOR's action bias: gamma = 1, beta = b_action, one entry per action
            with torch.no_grad():
                acts = torch.arange(self.model.cfg.num_actions)
                gamma, beta = self.model.modulation(None, acts)
            self.film = torch.cat((gamma, beta), 1).numpy()
            self.bank_action = acts.numpy()

    def decode(self, z: np.ndarray, film: np.ndarray, length: int) -> np.ndarray:
        """As OnnxGenerator.decode, with the checkpoint's decoder."""
        from umcvae.model import length_tensor
        out = np.empty((len(z), length, POSE_CHANNELS), dtype=np.float32)
        with self.torch.no_grad():
            for i in range(0, len(z), self.batch):
                f = self.torch.from_numpy(np.ascontiguousarray(film[i:i + self.batch]))
                out[i:i + self.batch] = self.model.decoder(
                    self.torch.from_numpy(z[i:i + self.batch]), f[..., :self.latent_dim], f[..., self.latent_dim:],
                    length_tensor(length)).numpy()
        return out


class PageMotion:
    """A generator whose motions go through the manifest's motion steps (umcvae.motion.run), as the
    page's do; foot_lock False: the page with its foot-lock toggle off."""

    def __init__(self, inner, joints_fn, steps, fps: float, foot_lock: bool = True):
        from umcvae.motion import MotionRequest
        self.inner, self.joints_fn, self.steps = inner, joints_fn, list(steps)
        self.request = MotionRequest(foot_lock=foot_lock, fps=fps)

    def generate(self, actions: np.ndarray, length: int, rng: np.random.Generator) -> np.ndarray:
        return self.generate_joints(actions, length, rng)[0]

    def generate_joints(self, actions: np.ndarray, length: int, rng: np.random.Generator):
        """-> (motion, its joints): the steps run forward kinematics once; the protocol takes both."""
        from umcvae.motion import run
        return run(self.inner.generate(actions, length, rng), self.request, self.steps, self.joints_fn)
