"""Real test-split clips for the page, beside generated ones (docs/architecture.md, "Real clips").

`python -m umcvae.data.real_clips [--data data/bandai10.npz] [--out public/models/real_clips]`

One test clip per action and style (the first by name), its middle `--frames` frames (all of a
shorter clip), in the page's pose layout (147 channels: 24 x 6D, then the root translation with
X/Z relative to the window's first frame, as the decoder gives it), float16: clips.bin holds the
frames one clip after the other, clips.json names each clip and carries the data's credit and
licence (CC BY-NC 4.0) and clips.bin's size and sha256. Re-running gives identical bytes.
"""
import argparse
import json
import os
import sys

import numpy as np

from umcvae.cli import command
from umcvae.io_utils import atomic_write_bytes, atomic_write_json, sha256_file
from umcvae.skeleton import POSE_CHANNELS, TRANSLATION_SLICE

CLIPS_FILE = "clips.bin"
INDEX_FILE = "clips.json"
SCHEMA = "umcvae-real-clips/1"
CREDIT = ("Bandai Namco Research Inc., Bandai-Namco-Research-Motiondataset "
          "(https://github.com/BandaiNamcoResearchInc/Bandai-Namco-Research-Motiondataset), "
          "retargeted to SMPL-24 by umcvae.data.prepare")


def choose_clips(ds, per_group: int = 1) -> list[int]:
    """The first `per_group` test clips by name of every (action, style) pair, in action, style order."""
    test = ds.clips("test")
    out = []
    for a in range(ds.num_actions):
        for s in range(ds.num_styles):
            group = [int(i) for i in test if ds.action[i] == a and ds.style[i] == s]
            out += sorted(group, key=lambda i: str(ds.clip_name[i]))[:per_group]
    return out


def clip_window(frames: np.ndarray, length: int) -> tuple[np.ndarray, int]:
    """The middle `length` frames of a clip [T, 147] (all of a shorter one), X/Z translation
    relative to its first frame -> (window, start)."""
    start = max(0, (len(frames) - length) // 2)
    w = frames[start:start + length].astype(np.float32).copy()
    xz = [TRANSLATION_SLICE.start, TRANSLATION_SLICE.start + 2]
    w[:, xz] -= w[:1, xz]
    return w, start


def write_real_clips(data: str, out: str, frames: int = 60, per_group: int = 1) -> dict:
    from umcvae.data.dataset import load_dataset
    ds = load_dataset(data)
    rows, clips, offset = [], [], 0
    for i in choose_clips(ds, per_group):
        w, start = clip_window(ds.clip(i), frames)
        rows.append(w.astype("<f2"))
        clips.append({"name": os.path.splitext(str(ds.clip_name[i]))[0], "action": str(ds.action_names[ds.action[i]]),
                      "style": str(ds.style_names[ds.style[i]]), "offset": offset, "frames": len(w),
                      "source_start": start})
        offset += len(w)
    atomic_write_bytes(os.path.join(out, CLIPS_FILE), np.concatenate(rows).tobytes(order="C"))
    path = os.path.join(out, CLIPS_FILE)
    index = {
        "schema": SCHEMA, "fps": int(ds.fps), "channels": POSE_CHANNELS, "dtype": "float16",
        "layout": "row-major [frames, 147] of every clip one after the other (clips[i].offset, clips[i].frames), "
                  "little-endian; the manifest's pose layout, X/Z translation relative to each clip's first frame",
        "data": os.path.basename(data), "split": "test",
        "license": "CC BY-NC 4.0", "credit": CREDIT, "non_commercial": True,
        "clips": clips,
        "files": {CLIPS_FILE: {"bytes": os.path.getsize(path), "sha256": sha256_file(path)}},
    }
    atomic_write_json(os.path.join(out, INDEX_FILE), index)
    return {"clips": len(clips), "frames": offset, "bytes": os.path.getsize(path)}


@command
def main(argv=None) -> int:
    p = argparse.ArgumentParser(description="write the real test clips the page shows beside generated ones")
    p.add_argument("--data", default="data/bandai10.npz")
    p.add_argument("--out", default="public/models/real_clips")
    p.add_argument("--frames", type=int, default=60, help="frames per clip (the middle of each clip)")
    p.add_argument("--per-group", type=int, default=1, help="clips per action and style")
    args = p.parse_args(argv)
    if args.frames < 16 or args.per_group < 1:
        print("error: --frames must be >= 16 and --per-group >= 1", file=sys.stderr)
        return 2
    print(json.dumps(write_real_clips(args.data, args.out, args.frames, args.per_group)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
