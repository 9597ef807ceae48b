"""Decoder latency: torch eager vs onnxruntime (Python) vs onnxruntime-web (Node, wasm), one run.

`python -m umcvae.bench [--decoder public/models/decoder.onnx] [--checkpoint ...] [--repeats 30]`

All three run single-threaded on the same inputs in the same minute; the table reports the
median latency, the ratio to torch eager and the achieved GFLOP/s against the decoder's FLOP
count (counted analytically from the config: GRU gates, the input and output Linears). The
onnxruntime-web figures come from `node scripts/bench.mjs`, started from here so that all rows
share one run (`--no-web` leaves them out: `npm run bench` starts this for its torch and
onnxruntime columns beside the web runtime at several thread counts). Machines are noisy: read the
ratios, not the milliseconds.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time

import numpy as np
import torch

from umcvae.cli import command
from umcvae.model import length_tensor, model_from_checkpoint
from umcvae.onnx_feeds import decoder_feeds

CASES = ((1, 60), (8, 60), (1, 120), (8, 120))


def decoder_flops(cfg, batch: int, frames: int) -> float:
    """Multiply-adds x 2 of one decoder call."""
    h, d, p = cfg.decoder_hidden, cfg.latent_dim, cfg.pose_channels
    gru_step = 3 * 2 * (h * h + h * h)  # input and hidden matmuls of the three gates
    e = cfg.time_encoding_dim
    per_frame = cfg.decoder_gru_layers * gru_step + 2 * e * h + 2 * h * p
    per_call = 2 * d * h
    if cfg.decoder_input == "mlp":  # two more Linears per frame
        per_frame += 2 * 2 * h * h
    if cfg.decoder_initial_state:  # z' -> every GRU's first state, once
        per_call += 2 * d * h * cfg.decoder_gru_layers
    return batch * (frames * per_frame + per_call)


def median_ms(fn, repeats: int) -> float:
    fn()  # warm-up
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append((time.perf_counter() - t0) * 1e3)
    return statistics.median(times)


def run_web(decoder: str, repeats: int) -> dict:
    script = os.path.join(os.path.dirname(__file__), "..", "..", "scripts", "bench.mjs")
    if not os.path.exists(script):
        return {}
    try:
        out = subprocess.run(["node", script, decoder, "--reps", str(repeats)],
                             capture_output=True, text=True, timeout=600, check=True).stdout
    except (OSError, subprocess.SubprocessError) as err:
        print(f"onnxruntime-web bench skipped: {err}", file=sys.stderr)
        return {}
    for line in reversed(out.strip().splitlines()):
        if line.startswith("{"):
            data = json.loads(line)
            return {(r["B"], r["T"]): r["median_ms"] for r in data.get("results", [])}
    return {}


@command
def main(argv=None) -> int:
    p = argparse.ArgumentParser(description="decoder latency benchmark")
    p.add_argument("--decoder", default="public/models/decoder.onnx")
    p.add_argument("--checkpoint", default="export/checkpoints/umcvae_bandai10.pt")
    p.add_argument("--repeats", type=int, default=30)
    p.add_argument("--no-web", action="store_true", help="torch and onnxruntime only (npm run bench adds the web runtime)")
    args = p.parse_args(argv)
    import onnxruntime as ort
    torch.set_num_threads(1)
    model, _ = model_from_checkpoint(args.checkpoint)
    cfg = model.cfg
    opts = ort.SessionOptions()
    opts.intra_op_num_threads = 1
    opts.inter_op_num_threads = 1
    session = ort.InferenceSession(args.decoder, opts, providers=["CPUExecutionProvider"])
    rows = []
    web = {} if args.no_web else run_web(args.decoder, args.repeats)
    for batch, frames in CASES:
        rng = np.random.default_rng(0)
        z, g, b = (rng.standard_normal((batch, cfg.latent_dim)).astype(np.float32) for _ in range(3))
        feeds = decoder_feeds(z, g, b, frames)
        tz, tg, tb = (torch.from_numpy(a) for a in (z, g, b))
        with torch.no_grad():
            t_torch = median_ms(lambda: model.decoder(tz, tg, tb, length_tensor(frames)), args.repeats)
        t_ort = median_ms(lambda: session.run(["motion"], feeds), args.repeats)
        rows.append({"B": batch, "T": frames, "torch_ms": t_torch, "ort_ms": t_ort,
                     "web_ms": web.get((batch, frames)), "gflop": decoder_flops(cfg, batch, frames) / 1e9})
    print("| B | T | torch eager ms | onnxruntime ms (ratio) | onnxruntime-web ms (ratio) | GFLOP/s torch / ort / web |")
    print("| --- | --- | --- | --- | --- | --- |")
    for r in rows:
        web_ms = r["web_ms"]
        web_txt = f"{web_ms:.1f} ({web_ms / r['torch_ms']:.2f}x)" if web_ms else "n/a"
        rates = [r["gflop"] / (t / 1e3) for t in (r["torch_ms"], r["ort_ms"], web_ms) if t]
        print(f"| {r['B']} | {r['T']} | {r['torch_ms']:.1f} | {r['ort_ms']:.1f} ({r['ort_ms'] / r['torch_ms']:.2f}x) "
              f"| {web_txt} | {' / '.join(f'{x:.1f}' for x in rates)} |")
    print(json.dumps({"results": rows}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
