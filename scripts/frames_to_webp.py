"""Assemble numbered PNG frames into an animated WebP of at most 2 MB (scripts/studio-animation.mjs).

    python scripts/frames_to_webp.py FRAMES_DIR OUT.webp MS_PER_FRAME

Lowers the quality, then the size, until the file fits; writes atomically.
"""
import os
import sys

from PIL import Image

LIMIT = 2 * 1024 * 1024


def main(folder: str, out: str, ms: float) -> int:
    names = sorted(n for n in os.listdir(folder) if n.endswith(".png"))
    if not names:
        print(f"error: {folder}: no PNG frames", file=sys.stderr)
        return 2
    frames = [Image.open(os.path.join(folder, n)).convert("RGB") for n in names]
    tmp = out + ".tmp"
    for scale in (1.0, 0.8, 0.66, 0.5):
        size = (int(frames[0].width * scale), int(frames[0].height * scale))
        scaled = frames if scale == 1.0 else [f.resize(size, Image.LANCZOS) for f in frames]
        for quality in (70, 55, 40):
            scaled[0].save(tmp, "WEBP", save_all=True, append_images=scaled[1:], duration=int(ms), loop=0,
                           quality=quality, method=4)
            if os.path.getsize(tmp) <= LIMIT:
                os.replace(tmp, out)
                print(f"{out}: {len(frames)} frames, {size[0]}x{size[1]}, quality {quality}, "
                      f"{os.path.getsize(out) / 1e6:.2f} MB")
                return 0
    os.remove(tmp)
    print(f"error: {out}: cannot fit {len(frames)} frames in 2 MB", file=sys.stderr)
    return 1


if __name__ == "__main__":
    if len(sys.argv) != 4:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1], sys.argv[2], float(sys.argv[3])))
