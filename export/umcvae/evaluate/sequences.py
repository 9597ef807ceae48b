"""Action sequences: one decoding pass with a per-frame FiLM schedule vs each segment decoded alone
and cross-faded (TEACH's baseline), on the same random 3-segment sequences.

    python -m umcvae.evaluate.sequences [--n 100] [--seed 0] [--md docs/sequences.md] [--json docs/sequences.json]
                                        [--readme docs/results.md]   (also fills its sequences table)
    python -m umcvae.evaluate.sequences --render docs/sequences.json --readme docs/results.md
                                        (the documents again from a saved result, nothing decoded)

Every sequence draws its actions (each differing from the previous), segment lengths, one bank
entry per segment (of its action) and one z, shared by all methods. Rows: the schedule with linear
(the page's default) transitions decoded in one pass on one clock (t = 0..T-1 over the whole
sequence) and the seams smoothed (umcvae.motion.run with the seam smoothing): what the page does; the same without the
smoothing; eased (smoothstep) transitions; and the baseline: segments decoded alone over their
frames and the far half of each transition, rotations slerped over the transition (eased), the root
re-based to continue where the motion so far is, heading included (sequence_ops.crossfade).

Measures (seam_metrics): the seam rotation ratio, FlowMDM's Peak Jerk and Area Under the Jerk
over 1 s around each seam with real clips' jerk as the reference, TEACH's transition distance;
per segment the recognizer's accuracy on its middle window and the dynamics (limb speed, steps
per second, foot skating) over real's. Then how quality falls with a segment's position in long
sequences (6 x 100 frames = 600 frames, one pass), next to the same segments decoded alone.
"""
from __future__ import annotations

import argparse
import json
import os
import time

import numpy as np

from umcvae.cli import command
from umcvae.evaluate import seam_metrics as sm
from umcvae.evaluate.sequence_ops import crossfade, pose_rotations, segment_spans
from umcvae.motion import MOTION_STEPS, MotionRequest, run
from umcvae.schedule import layout, schedule

# the seam smoothing of the manifest's motion steps: the seam measures are of the decoder's and that
# step's motion (the foot lock moves the root alone)
SEAM_STEPS = [step for step in MOTION_STEPS if step["name"] == "seam_smoothing"]

# (kind, easing, seams smoothed)
METHODS = (("schedule", "linear", True), ("schedule", "linear", False), ("schedule", "smooth", True),
           ("crossfade", "smooth", False))
LABELS = {METHODS[0]: "one pass, linear, seams smoothed (the page's)",
          METHODS[1]: "one pass, linear, seams not smoothed",
          METHODS[2]: "one pass, eased, seams smoothed",
          METHODS[3]: "alone + cross-fade (baseline)"}


class SequenceDecoder:
    """A torch checkpoint's decoder with its FiLM bank (TorchGenerator), or with `models`, an
    exported decoder.onnx that takes schedules and its film_bank.bin (OnnxGenerator)."""

    def __init__(self, checkpoint: str, bank: str, models: str | None = None, threads: int = 2):
        import torch

        from umcvae.evaluate.generators import OnnxGenerator, TorchGenerator
        self.torch = torch
        self.gen = OnnxGenerator(models, threads=threads) if models else TorchGenerator(checkpoint, bank)
        self.d = self.gen.latent_dim

    def one_pass(self, z: np.ndarray, rows: np.ndarray, frames, transition: int, easing: str,
                 smooth: bool = True) -> np.ndarray:
        """The sequence decoded in one pass from its per-frame FiLM schedule, on one clock; smooth:
        the seams blended with the motion's low-pass (umcvae.motion.run's seam smoothing), as the page does."""
        film = schedule(rows, frames, transition, easing)[None]
        motion = self.gen.decode(z[None], film, film.shape[1])
        steps = SEAM_STEPS if smooth else []
        return run(motion, MotionRequest(segments=tuple(int(f) for f in frames)), steps, None)[0][0]

    def alone(self, z: np.ndarray, row: np.ndarray, length: int) -> np.ndarray:
        """One segment as a clip of its own."""
        return self.gen.decode(z[None], row[None], int(length))[0]

    def crossfaded(self, z, rows, frames, transition: int, easing: str) -> np.ndarray:
        parts = [self.alone(z, r, b - a) for r, (a, b) in zip(rows, segment_spans(frames, transition))]
        return crossfade(parts, frames, transition, easing)


def random_sequences(rng: np.random.Generator, n: int, segments: int, lengths, bank_action: np.ndarray,
                     num_actions: int, latent: int) -> list[dict]:
    out = []
    for _ in range(n):
        acts = [int(rng.integers(num_actions))]
        while len(acts) < segments:
            a = int(rng.integers(num_actions - 1))
            acts.append(a + (a >= acts[-1]))
        frames = [int(f) for f in rng.integers(lengths[0], lengths[1] + 1, size=segments)]
        rows = [int(rng.choice(np.flatnonzero(bank_action == a))) for a in acts]
        out.append({"actions": acts, "frames": frames, "rows": rows, "z": rng.standard_normal(latent).astype(np.float32)})
    return out


def middle_windows(joints_fn, pose: np.ndarray, frames, win: int) -> list[np.ndarray]:
    """Each segment's middle `win` frames as joints, the pose window re-based to start at the origin
    facing +Z (train_utils.windows.canonicalize), as the recognizer's training windows and the
    evaluation's clips start: a later segment of a sequence faces wherever the path has turned it."""
    import torch

    from umcvae.train_utils.windows import canonicalize
    starts, _ = layout(frames, 0)
    cut = [int(s + (f - win) // 2) for s, f in zip(starts, frames)]
    windows = np.stack([pose[a:a + win] for a in cut]).astype(np.float32)
    return list(joints_fn(canonicalize(torch.from_numpy(windows)).numpy()))


def segment_quality(windows: np.ndarray, labels: np.ndarray, recognizer, names, real_dyn) -> dict:
    from umcvae.evaluate.dynamics import dynamics, ratios_to_real
    from umcvae.evaluate.recognizer import extract
    logits, _ = extract(recognizer, windows)
    out = {"accuracy": float((logits.argmax(1) == labels).mean()), "segments": int(len(labels))}
    dyn = dynamics(windows, labels, names)
    out["dynamics"] = dyn
    if real_dyn is not None:
        ratio = ratios_to_real(dyn, real_dyn)
        limbs = [v.get("ankles", v.get("wrists")) for k, v in ratio.items() if k != "skating"]
        steps = [v["steps_per_s"] for k, v in ratio.items() if k != "skating" and "steps_per_s" in v]
        out["limb_over_real"] = float(np.mean(limbs))
        out["steps_over_real"] = float(np.mean(steps)) if steps else None
        out["skating_over_real"] = float(ratio["skating"])
    return out


def real_reference(data: str, joints_fn, win: int, rng: np.random.Generator, recognizer) -> dict:
    """Real test clips: windows of `win` frames (recognizer, dynamics) and 1-second jerk windows."""
    from umcvae.evaluate.data import load_real
    from umcvae.evaluate.dynamics import dynamics
    from umcvae.evaluate.recognizer import extract
    from umcvae.evaluate.windows import real_windows
    real, names = load_real(data)
    clips = real.test if len(real.test) else real.train
    labels = real.action[clips]
    windows = joints_fn(real_windows(real.frames, real.clip_start, real.clip_length, clips, win, rng))
    jw = joints_fn(real_windows(real.frames, real.clip_start, real.clip_length, clips, sm.JERK_WINDOW + 3, rng))
    reference = float(sm.jerk(jw).mean())
    peak, area = sm.window_jerk(jw, reference)
    logits, _ = extract(recognizer, windows)
    return {"clips": int(len(clips)), "names": names, "jerk_reference": reference, "peak_jerk": float(peak.mean()),
            "auj": float(area.mean()), "accuracy": float((logits.argmax(1) == labels).mean()),
            "dynamics": dynamics(windows, labels, names)}


def evaluate_method(dec: SequenceDecoder, seqs, method, transition, joints_fn, win, recognizer, names, real) -> dict:
    kind, easing, smooth = method
    ratios, peaks, areas, dists, inside, windows, labels, inside_peaks, peak_joints = [], [], [], [], [], [], [], [], []
    reference = real["jerk_reference"] if real else 0.0
    for s in seqs:
        rows = dec.gen.film[s["rows"]]
        pose = (dec.one_pass(s["z"], rows, s["frames"], transition, easing, smooth) if kind == "schedule"
                else dec.crossfaded(s["z"], rows, s["frames"], transition, easing))
        joints = joints_fn(pose)
        ratios.append(sm.rotation_ratio(pose_rotations(pose), s["frames"], transition))
        for peak, area in sm.seam_jerk(joints, s["frames"], reference):
            peaks.append(peak)
            areas.append(area)
        inside_peaks += sm.inside_peak_jerk(joints, s["frames"])
        peak_joints += sm.seam_peak_joints(joints, s["frames"])
        d, rest = sm.transition_distance(joints, s["frames"])
        dists += d
        inside.append(rest)
        windows += middle_windows(joints_fn, pose, s["frames"], win)
        labels += s["actions"]
    out = {"method": LABELS[method], "kind": kind, "easing": easing, "smooth": smooth, "inside_peak_jerk": float(np.mean(inside_peaks)) if inside_peaks else None,
           "seam_peak_at_hands": float(np.isin(peak_joints, sm.HAND_JOINTS).mean()) if peak_joints else None,
           "rotation_ratio": {"mean": float(np.mean(ratios)), "median": float(np.median(ratios)), "max": float(np.max(ratios))},
           "peak_jerk": float(np.mean(peaks)), "auj": float(np.mean(areas)),
           "transition_distance_cm": float(np.mean(dists)), "inside_step_cm": float(np.mean(inside))}
    out.update(segment_quality(np.stack(windows), np.array(labels), recognizer, names, real and real["dynamics"]))
    return out


def by_position(dec: SequenceDecoder, seqs, transition, joints_fn, win, recognizer, names, real) -> list[dict]:
    """Per position in the long sequences: one pass (as the page decodes) vs the same segments alone."""
    per = {"one_pass": {}, "alone": {}}
    for s in seqs:
        rows = dec.gen.film[s["rows"]]
        pose = dec.one_pass(s["z"], rows, s["frames"], transition, "linear")
        for k, w in enumerate(middle_windows(joints_fn, pose, s["frames"], win)):
            per["one_pass"].setdefault(k, []).append((w, s["actions"][k]))
        for k, (row, f) in enumerate(zip(rows, s["frames"])):
            w = middle_windows(joints_fn, dec.alone(s["z"], row, f), [f], win)[0]
            per["alone"].setdefault(k, []).append((w, s["actions"][k]))
    out = []
    starts, _ = layout(seqs[0]["frames"], 0)
    for k in sorted(per["one_pass"]):
        row = {"position": k + 1, "start_frame": int(starts[k])}
        for key in per:
            ws, ls = zip(*per[key][k])
            row[key] = segment_quality(np.stack(ws), np.array(ls), recognizer, names, real and real["dynamics"])
        out.append(row)
    return out


def fmt(v, digits=2) -> str:
    return "n/a" if v is None else f"{v:.{digits}f}"


def markdown(result: dict) -> str:
    rows, real = result["methods"], result.get("real")
    p = result["protocol"]
    head = "| | " + " | ".join(r["method"] for r in rows) + (" | real clips |" if real else " |")
    lines = [f"{p['sequences']} random {p['segments']}-segment sequences ({p['lengths'][0]}-{p['lengths'][1]} frames a "
             f"segment, {p['transition']}-frame transitions, seed {p['seed']}); model `{p['checkpoint']}` "
             f"(sha256 {p['checkpoint_sha256'][:12]}).", "", head, "|---" * (len(rows) + 1 + bool(real)) + "|"]

    def line(name, get, ref=""):
        lines.append(f"| {name} | " + " | ".join(get(r) for r in rows) + (f" | {ref} |" if real else " |"))
    line("seam rotation change / p99 inside (mean, median)", lambda r: f"{fmt(r['rotation_ratio']['mean'])}, {fmt(r['rotation_ratio']['median'])}", "1 or less")
    line("Peak Jerk at the seams (m/s³)", lambda r: fmt(r["peak_jerk"], 0), real and fmt(real["peak_jerk"], 0))
    line("Peak Jerk inside the segments (1-s windows clear of the seams)", lambda r: fmt(r.get("inside_peak_jerk"), 0),
         real and fmt(real["peak_jerk"], 0))
    line("seams whose Peak Jerk is at a wrist or hand", lambda r: "n/a" if r.get("seam_peak_at_hands") is None
         else f"{100 * r['seam_peak_at_hands']:.0f}%")
    line("Area Under the Jerk at the seams (m/s²)", lambda r: fmt(r["auj"], 1), real and fmt(real["auj"], 1))
    line("transition distance (cm; inside segments)", lambda r: f"{fmt(r['transition_distance_cm'])} ({fmt(r['inside_step_cm'])})")
    line("recognizer accuracy per segment (middle window)", lambda r: f"{100 * r['accuracy']:.1f}%", real and f"{100 * real['accuracy']:.1f}%")
    line("limb speed / real (mean over actions)", lambda r: fmt(r.get("limb_over_real")), "1")
    line("steps per second / real (locomotion)", lambda r: fmt(r.get("steps_over_real")), "1")
    line("foot skating / real", lambda r: fmt(r.get("skating_over_real")), "1")
    pos = result.get("positions") or []
    if pos:
        keys = [k for k in ("one_pass", "alone") if k in pos[0]]
        names = {"one_pass": "one pass", "alone": "alone"}
        lines += ["", f"Quality by a segment's position in {p['long_sequences']} sequences of {p['long_segments']} x "
                  f"{p['long_frames']} frames, one pass on one clock with the seams smoothed (as the page decodes), next to "
                  "the same segments decoded alone:", "",
                  "| position (first frame) | " + " | ".join(f"accuracy, {names[k]}" for k in keys) + " | "
                  + " | ".join(f"limb speed / real, {names[k]}" for k in keys) + " |", "|---" * (1 + 2 * len(keys)) + "|"]
        for r in pos:
            lines.append(f"| {r['position']} ({r['start_frame']}) | " + " | ".join(f"{100 * r[k]['accuracy']:.1f}%" for k in keys)
                         + " | " + " | ".join(fmt(r[k].get("limb_over_real")) for k in keys) + " |")
    return "\n".join(lines) + "\n"


def load_result(path: str) -> dict:
    """A saved result (docs/sequences.json); InputError naming the file when it is not one."""
    from umcvae.errors import InputError
    try:
        with open(path) as f:
            result = json.load(f)
    except FileNotFoundError:
        raise InputError(path, "no such file, expected a result of python -m umcvae.evaluate.sequences") from None
    except json.JSONDecodeError as e:
        raise InputError(path, f"is not JSON ({e}), expected a result of python -m umcvae.evaluate.sequences") from None
    missing = [k for k in ("protocol", "methods") if not isinstance(result, dict) or k not in result]
    if missing:
        raise InputError(path, f"lacks {missing}: not a result of python -m umcvae.evaluate.sequences")
    return result


README_MARKERS = ("<!-- sequences:start -->", "<!-- sequences:end -->")


def readme_table(result: dict) -> str:
    """The README's short form: the comparison table, with the command and the full document named."""
    text = markdown(result).split("\n\nQuality by a segment's position")[0].rstrip()
    dynamics = ("| limb speed", "| steps per second", "| foot skating")  # in docs/sequences.md
    text = "\n".join(line for line in text.split("\n") if not line.startswith(dynamics))
    return (f"{text}\n\n`python -m umcvae.evaluate.sequences` ({result['protocol']['seconds'] / 60:.0f} min on a 2-core CPU); "
            "the dynamics of each segment and its quality by position in 600-frame sequences: [docs/sequences.md](docs/sequences.md).")


def write_documents(result: dict, md: str | None, json_path: str | None, readme: str | None) -> str:
    """docs/sequences.md, docs/sequences.json and the README block from one result (atomic writes)."""
    from umcvae.evaluate.table import fill_between_markers
    from umcvae.io_utils import atomic_write_bytes
    text = markdown(result)
    docs = ((json_path, json.dumps(result, indent=1) + "\n"), (md, "# Action sequences: one pass vs cross-fade\n\n"
            "Written by `python -m umcvae.evaluate.sequences` (see its docstring for the measures).\n\n" + text))
    for path, body in docs:
        if path:
            os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
            atomic_write_bytes(path, body.encode())
    if readme:
        fill_between_markers(readme, readme_table(result), *README_MARKERS)
    return text


def sha256(path: str) -> str:
    import hashlib
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


@command
def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--checkpoint", default="export/checkpoints/umcvae_bandai10.pt")
    p.add_argument("--bank", default="export/checkpoints/film_bank_bandai10.npz")
    p.add_argument("--models", default=None, help="an export folder: its decoder.onnx and film_bank.bin instead of the checkpoint")
    p.add_argument("--recognizer", default="export/checkpoints/recognizer_bandai10.pt")
    p.add_argument("--body", default="public/models/body.glb")
    p.add_argument("--data", default="data/bandai10.npz", help="real clips for the references ('' for none)")
    p.add_argument("--n", type=int, default=100)
    p.add_argument("--segments", type=int, default=3)
    p.add_argument("--lengths", type=int, nargs=2, default=(80, 120))
    p.add_argument("--transition", type=int, default=12)
    p.add_argument("--window", type=int, default=64, help="recognizer window in each segment's middle")
    p.add_argument("--long", type=int, default=20, help="long sequences for quality by position (0: none)")
    p.add_argument("--long-segments", type=int, default=6)
    p.add_argument("--long-frames", type=int, default=100)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--md", default="docs/sequences.md")
    p.add_argument("--json", default="docs/sequences.json")
    p.add_argument("--readme", default=None, help="a README with <!-- sequences:start/end --> markers to fill")
    p.add_argument("--render", metavar="JSON", help="write the documents from this saved result; decode nothing")
    a = p.parse_args(argv)
    if a.render:
        result = load_result(a.render)
        print(write_documents(result, a.md, None, a.readme))  # the result itself is left as it is
        return 0
    import torch

    from umcvae.evaluate.recognizer import load_recognizer
    from umcvae.motion_joints import JointsFromPoses
    torch.set_num_threads(a.threads)
    t0 = time.time()
    dec = SequenceDecoder(a.checkpoint, a.bank, a.models, a.threads)
    recognizer, _ = load_recognizer(a.recognizer)
    joints_fn = JointsFromPoses(a.body)
    from umcvae.bank import load_bank
    names = ([x["name"] for x in dec.gen.manifest["actions"]] if a.models
             else [str(x) for x in load_bank(a.bank)["action_names"]])
    win = min(a.window, a.lengths[0], a.long_frames if a.long else a.window)
    rng = np.random.default_rng(a.seed)
    seqs = random_sequences(rng, a.n, a.segments, a.lengths, dec.gen.bank_action, len(names), dec.d)
    real = real_reference(a.data, joints_fn, win, np.random.default_rng(a.seed + 1), recognizer) if a.data else None
    methods = [evaluate_method(dec, seqs, m, a.transition, joints_fn, win, recognizer, names, real) for m in METHODS]
    positions = []
    if a.long:
        long_seqs = random_sequences(np.random.default_rng(a.seed + 2), a.long, a.long_segments,
                                     (a.long_frames, a.long_frames), dec.gen.bank_action, len(names), dec.d)
        positions = by_position(dec, long_seqs, a.transition, joints_fn, win, recognizer, names, real)
    source = os.path.join(a.models, dec.gen.manifest["decoder"]["file"]) if a.models else a.checkpoint
    protocol = {"sequences": a.n, "segments": a.segments, "lengths": list(a.lengths), "transition": a.transition,
                "window": win, "seed": a.seed, "checkpoint": source, "checkpoint_sha256": sha256(source),
                "bank": a.bank, "recognizer": a.recognizer, "data": a.data or None, "long_sequences": a.long,
                "long_segments": a.long_segments, "long_frames": a.long_frames, "seconds": round(time.time() - t0, 1)}
    result = {"protocol": protocol, "methods": methods, "positions": positions}
    if real:
        result["real"] = {k: v for k, v in real.items() if k != "names"}
    print(write_documents(result, a.md, a.json, a.readme))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
