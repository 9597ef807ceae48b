"""Build the training sets from the Bandai Namco Research Motiondataset.

    python -m umcvae.data.prepare [--source DIR] [--cache DIR] [--out data] [--fps 20]
                                  [--only bandai10|bandai18] [--workers 2]

Writes data/bandai10.npz (dataset-2's 10 contents) and data/bandai18.npz (adds dataset-1's
contents with >= 15 clips; dataset-1's walk and run join dataset-2's) in the format of
docs/architecture.md, and prints clips/frames per class and the retargeting fidelity.

--source holds either the two archives (Bandai-Namco-Research-Motiondataset-{1,2}.tar.gz, as in
../shared/data/bandai-namco) or their unpacked folders; archives are unpacked into --cache once.
"""
from __future__ import annotations

import argparse
import os
import sys
import tarfile
import tempfile
import time
from dataclasses import dataclass
from multiprocessing import Pool
from pathlib import Path

import numpy as np

from umcvae.data.bvh import read_bvh
from umcvae.data.joint_maps import BANDAI
from umcvae.data.mirror import mirror_action_table
from umcvae.data.split import TEST_FRACTION, stratified_split
from umcvae.data.retarget import build_skeleton_retarget, retarget_clip
from umcvae.data.target_body import load_target_body
from umcvae.cli import command
from umcvae.errors import InputError
from umcvae.skeleton import DEFAULT_FPS, POSE_CHANNELS

REPO = Path(__file__).resolve().parents[3]
DEFAULT_SOURCE = REPO.parent / "shared" / "data" / "bandai-namco"
DATA_URL = "https://github.com/BandaiNamcoResearchInc/Bandai-Namco-Research-Motiondataset"
PARTS = {1: "Bandai-Namco-Research-Motiondataset-1", 2: "Bandai-Namco-Research-Motiondataset-2"}

# Dataset-2's contents in its README's order (this order is the action index).
BANDAI10_ACTIONS = (
    "walk", "walk-turn-left", "walk-turn-right", "run", "wave-both-hands", "wave-left-hand",
    "wave-right-hand", "raise-up-both-hands", "raise-up-left-hand", "raise-up-right-hand",
)
# Dataset-1's contents with at least 15 clips that dataset-2 lacks.
BANDAI18_EXTRA = ("bow", "bye", "byebye", "dash", "guide", "walk-back", "walk-left", "walk-right")
BANDAI10_STYLES = ("active", "elderly", "exhausted", "feminine", "masculine", "normal", "youthful")
JUMP_LIMIT_DEG = 30.0


@dataclass(frozen=True)
class ClipRef:
    """One source clip: path, dataset part (1 or 2), content and style names from its file name."""

    path: Path
    part: int
    content: str
    style: str

    @property
    def name(self) -> str:
        return self.path.name


class SourceMissing(FileNotFoundError):
    pass


def parse_clip_name(path: Path) -> ClipRef:
    """'dataset-N_{content}_{style}_{id}.bvh' -> ClipRef (names never contain '_')."""
    parts = path.stem.split("_")
    if len(parts) != 4 or not parts[0].startswith("dataset-"):
        raise ValueError(f"{path}: expected a name dataset-N_content_style_id.bvh")
    return ClipRef(path, int(parts[0].split("-")[1]), parts[1], parts[2])


def _unpack(archive: Path, cache: Path, folder: str) -> Path:
    """Unpack archive into cache/folder (via a temporary folder, so a crash leaves no half copy)."""
    cache.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=".unpack-", dir=cache))
    print(f"unpacking {archive} -> {cache / folder}", flush=True)
    with tarfile.open(archive, "r:gz") as tar:
        tar.extractall(tmp, filter="data")
    inner = tmp / folder if (tmp / folder).is_dir() else tmp
    os.replace(inner, cache / folder)
    if tmp.exists():
        import shutil
        shutil.rmtree(tmp, ignore_errors=True)
    return cache / folder


def locate_part(part: int, source: Path, cache: Path) -> Path:
    """Folder holding data/*.bvh of dataset part 1 or 2, unpacking the archive if needed."""
    folder = PARTS[part]
    for cand in (source / folder, cache / folder):
        if (cand / "data").is_dir() and any((cand / "data").glob("*.bvh")):
            return cand
    archive = source / f"{folder}.tar.gz"
    if archive.is_file():
        return _unpack(archive, cache, folder)
    raise SourceMissing(
        f"{source}: Bandai Namco motion data not found: expected {archive} (or its unpacked folder "
        f"{source / folder}) and found neither. Get the data by cloning {DATA_URL} and pass "
        f"the folder holding {folder}.tar.gz or {folder}/ with --source DIR.")


def list_clips(root: Path) -> list[ClipRef]:
    return sorted((parse_clip_name(p) for p in (root / "data").glob("*.bvh")),
                  key=lambda c: c.name)


def missing_bvh(root: Path) -> list[str]:
    """Clips whose .json label file exists but whose .bvh does not (skipped)."""
    return sorted(p.with_suffix(".bvh").name for p in (root / "data").glob("*.json")
                  if not p.with_suffix(".bvh").is_file())


def select(name: str, part1: list[ClipRef], part2: list[ClipRef]):
    """(clips, action_names, style_names) of dataset `name` ('bandai10' or 'bandai18')."""
    if name == "bandai10":
        actions = BANDAI10_ACTIONS
        clips = [c for c in part2 if c.content in actions]
    elif name == "bandai18":
        actions = BANDAI10_ACTIONS + BANDAI18_EXTRA
        clips = [c for c in part2 if c.content in actions] + \
                [c for c in part1 if c.content in actions]
    else:
        raise ValueError(f"unknown dataset {name!r}")
    # Styles: dataset-2's seven, then dataset-1's in order of first appearance (sorted names).
    # Only identical names are merged (dataset-1's old/tired/masculinity are kept apart from
    # dataset-2's elderly/exhausted/masculine: different sessions and directions to the actors).
    styles = list(BANDAI10_STYLES)
    for c in sorted(clips, key=lambda c: (c.part, c.name)):
        if c.style not in styles:
            styles.append(c.style)
    return clips, tuple(actions), tuple(styles)


def first_per_action(clips: list[ClipRef], n: int) -> list[ClipRef]:
    """At most n clips of each content, taken round-robin over styles (quick checks, CI)."""
    ordered = sorted(clips, key=lambda c: (c.path.stem.rsplit("_", 1)[-1], c.name))
    kept, count = [], {}
    for c in ordered:
        if count.get(c.content, 0) < n:
            count[c.content] = count.get(c.content, 0) + 1
            kept.append(c)
    return sorted(kept, key=lambda c: c.name)


def split_clips(clips: list[ClipRef], fraction: float = TEST_FRACTION) -> np.ndarray:
    """[C] int8 (1 = test): stratified by (dataset part, content), spread over styles, see
    umcvae.data.split. Stratifying by part keeps bandai10's split identical to bandai18's
    split of the same dataset-2 clips."""
    return stratified_split([c.name for c in clips], [(c.part, c.content) for c in clips],
                            [c.style for c in clips], fraction)


def _work(args):
    """Worker: parse and retarget one clip -> (frames, stats) (top level for multiprocessing).
    Every failure leaves as an InputError naming the file: it survives the trip back to the
    parent process, where an exception that cannot be unpickled would hang pool.map."""
    path = args[0]
    try:
        return _retarget_one(*args)
    except InputError:
        raise
    except Exception as e:
        raise InputError(path, f"could not be retargeted ({type(e).__name__}: {e})") from e


def _retarget_one(path, fps, body_path):
    motion = read_bvh(path)
    skel = build_skeleton_retarget(motion, BANDAI, _target(body_path))
    r = retarget_clip(skel, motion, fps)
    err = r.error_cm[:, skel.mapped]
    bad = int(np.sum((r.jump_out > JUMP_LIMIT_DEG) & (r.jump_src <= JUMP_LIMIT_DEG)))
    stats = dict(err_sum=float(err.sum()), err_n=int(err.size), err_max=float(err.max()),
                 jump_bad=bad, jump_max=float(r.jump_out.max(initial=0.0)),
                 jump_src_max=float(r.jump_src.max(initial=0.0)),
                 jump_dst_max=float(r.jump_out_dst.max(initial=0.0)),
                 scale=skel.translation_scale, source_frames=motion.num_frames)
    return r.frames, stats


_TARGETS = {}


def _target(body_path):
    if body_path not in _TARGETS:
        _TARGETS[body_path] = load_target_body(body_path)
    return _TARGETS[body_path]


def retarget_all(clips: list[ClipRef], fps: float, body_path, workers: int):
    """{clip name: (frames, stats)} for the clips, parsed with `workers` processes."""
    jobs = [(str(c.path), fps, str(body_path)) for c in clips]
    if workers <= 1:
        results = list(map(_work, jobs))
    else:
        with Pool(workers) as pool:
            results = pool.map(_work, jobs, chunksize=8)
    return {c.name: r for c, r in zip(clips, results)}


def write_npz_atomic(path: Path, **arrays) -> None:
    """savez_compressed to a temporary file next to `path`, then rename over it."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.stem}-", suffix=".npz", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            np.savez_compressed(f, **arrays)
        os.chmod(tmp, 0o644)  # mkstemp makes 0600; the file is meant to be shared
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def build_arrays(clips, actions, styles, results, fps, scale):
    """The dataset file's arrays (docs/architecture.md)."""
    frames = [results[c.name][0] for c in clips]
    lengths = np.array([len(f) for f in frames], np.int64)
    starts = np.concatenate(([0], np.cumsum(lengths)[:-1])).astype(np.int64)
    all_frames = np.concatenate(frames).astype(np.float32)
    assert all_frames.shape[1] == POSE_CHANNELS
    return dict(
        frames=all_frames, clip_start=starts, clip_length=lengths,
        action=np.array([actions.index(c.content) for c in clips], np.int64),
        style=np.array([styles.index(c.style) for c in clips], np.int64),
        action_names=np.array(actions), style_names=np.array(styles),
        clip_name=np.array([c.name for c in clips]),
        split=split_clips(clips), fps=np.array(fps, np.float64),
        translation_scale=np.array(scale, np.float64),
        mirror_action=mirror_action_table(actions),
    )


def fidelity_report(stats: list[dict]) -> dict:
    """Aggregate per-clip stats: mean/max error (cm), jump violations, max jumps (degrees)."""
    n = sum(s["err_n"] for s in stats)
    return dict(mean_cm=sum(s["err_sum"] for s in stats) / max(n, 1),
                max_cm=max(s["err_max"] for s in stats),
                jump_violations=sum(s["jump_bad"] for s in stats),
                jump_max=max(s["jump_max"] for s in stats),
                jump_src_max=max(s["jump_src_max"] for s in stats),
                jump_dst_max=max(s["jump_dst_max"] for s in stats), clips=len(stats))


def print_table(name, arrays):
    a, s, sp = arrays["action"], arrays["style"], arrays["split"]
    print(f"\n{name}: {len(a)} clips, {len(arrays['frames'])} frames at {float(arrays['fps']):g} fps, "
          f"train {int((sp == 0).sum())} / test {int((sp == 1).sum())} clips")
    print(f"  {'action':22s} {'clips':>6s} {'frames':>8s} {'test':>5s}")
    for k, n in enumerate(arrays["action_names"]):
        m = a == k
        print(f"  {n:22s} {int(m.sum()):6d} {int(arrays['clip_length'][m].sum()):8d} "
              f"{int((sp[m] == 1).sum()):5d}")
    print(f"  {'style':22s} {'clips':>6s} {'frames':>8s}")
    for k, n in enumerate(arrays["style_names"]):
        m = s == k
        print(f"  {n:22s} {int(m.sum()):6d} {int(arrays['clip_length'][m].sum()):8d}")


@command
def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m umcvae.data.prepare", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--source", type=Path, default=DEFAULT_SOURCE)
    ap.add_argument("--cache", type=Path, default=REPO / "data" / "cache")
    ap.add_argument("--out", type=Path, default=REPO / "data")
    ap.add_argument("--fps", type=float, default=float(DEFAULT_FPS))
    ap.add_argument("--only", choices=("bandai10", "bandai18"), action="append")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--per-action", type=int, default=0,
                    help="keep at most N clips per action (a small set for quick checks; 0 = all)")
    ap.add_argument("--body", type=Path, default=None,
                    help="body asset for leg length/rest (default public/models/body.glb if present)")
    args = ap.parse_args(argv)
    t0 = time.time()
    names = args.only or ["bandai10", "bandai18"]
    roots = {2: locate_part(2, args.source, args.cache)}
    if "bandai18" in names:
        roots[1] = locate_part(1, args.source, args.cache)
    part2 = list_clips(roots[2])
    part1 = list_clips(roots[1]) if 1 in roots else []
    from umcvae.data.target_body import DEFAULT_BODY_PATH
    body_path = args.body or DEFAULT_BODY_PATH
    target = load_target_body(body_path)
    print(f"target body: {target.source}; leg length {target.leg_length():.4f} m, "
          f"rest pelvis height {target.pelvis_height:.4f} m", flush=True)

    wanted, seen = [], set()
    selections = {n: select(n, part1, part2) for n in names}
    if args.per_action:
        selections = {n: (first_per_action(clips, args.per_action), a, st)
                      for n, (clips, a, st) in selections.items()}
    for clips, _, _ in selections.values():
        for c in clips:
            if c.name not in seen:
                seen.add(c.name)
                wanted.append(c)
    results = retarget_all(wanted, args.fps, body_path, args.workers)
    print(f"retargeted {len(results)} clips in {time.time() - t0:.1f} s", flush=True)

    stats2 = [results[c.name][1] for c in wanted if c.part == 2]
    fid = fidelity_report(stats2)
    print(f"\nfidelity over dataset-2 ({fid['clips']} clips, every source frame, mapped joints, "
          f"FK on the source's bone lengths after the float32 6D round trip): "
          f"mean {fid['mean_cm']:.2e} cm, max {fid['max_cm']:.2e} cm")
    print(f"rotation jumps > {JUMP_LIMIT_DEG:g} deg between consecutive frames where the source "
          f"has none: {fid['jump_violations']}; largest jump retargeted {fid['jump_max']:.1f} deg, "
          f"source {fid['jump_src_max']:.1f} deg (30 fps); stored frames at {args.fps:g} fps: "
          f"{fid['jump_dst_max']:.1f} deg")
    scales = np.array([results[c.name][1]["scale"] for c in wanted])
    if np.ptp(scales) > 1e-6 * scales.mean():
        print(f"warning: translation scale varies between clips: {scales.min()}..{scales.max()}")
    scale = float(scales.mean())
    print(f"translation_scale {scale:.6f} (target leg {target.leg_length():.4f} m / source leg; "
          f"target: {target.source})")

    for name, (clips, actions, styles) in selections.items():
        arrays = build_arrays(clips, actions, styles, results, args.fps, scale)
        out = args.out / f"{name}.npz"
        write_npz_atomic(out, **arrays)
        print_table(name, arrays)
        print(f"  wrote {out} ({out.stat().st_size / 1e6:.1f} MB)")
    missing = [n for r in roots.values() for n in missing_bvh(r)]
    print(f"\ndone in {time.time() - t0:.1f} s (missing source files skipped: {missing or 'none'})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
