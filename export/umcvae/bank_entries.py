"""The FiLM bank's per-entry metadata in manifest.json, compactly (issue 36).

Written as one entry object per row it was most of the manifest (216 of its 303 kB), which the page
downloads before anything else. `film_bank.entries` is instead one object of columns:

    {"format": "columns/1",
     "action": [value, count, value, count, ...],   # run-length: `count` rows in a row have `value`
     "style":  [value, count, ...],
     "start":  [value, count, ...],                  # the window's first frame, -1: the whole clip
     "clip_suffix": ".bvh",                          # the end every clip name shares ("" if none)
     "clip": "0:dataset-2_walk_active_002\\n24:3\\n..."}  # front-coded, one line a row: the number of
                                                     # leading characters shared with the row before,
                                                     # ":", the rest (the suffix left off)

The page expands it to the same rows (web/generator/bankEntries.ts; it still reads the list of
objects of an older export); expand_entries here is its Python twin, the tests hold them together.
"""
import os

FORMAT = "columns/1"


def runs(values) -> list[int]:
    """[value, count, ...] of consecutive equal values."""
    out: list[int] = []
    for v in (int(x) for x in values):
        if out and out[-2] == v:
            out[-1] += 1
        else:
            out += [v, 1]
    return out


def unrun(flat, count: int) -> list[int]:
    values = [v for v, n in zip(flat[::2], flat[1::2]) for _ in range(n)]
    if len(flat) % 2 or len(values) != count:
        raise ValueError(f"runs give {len(values)} rows, expected {count}")
    return values


def _shared(a: str, b: str) -> int:
    n = 0
    while n < min(len(a), len(b)) and a[n] == b[n]:
        n += 1
    return n


def front_code(names) -> tuple[str, str]:
    """(suffix, text): the names' common suffix and one line per name, front-coded against the one before."""
    names = [str(n) for n in names]
    if any("\n" in n for n in names):
        raise ValueError("a clip name holds a line break")
    suffix = os.path.commonprefix([n[::-1] for n in names])[::-1] if names else ""
    stems = [n[: len(n) - len(suffix)] for n in names]
    lines, prev = [], ""
    for s in stems:
        k = _shared(prev, s)
        lines.append(f"{k}:{s[k:]}")
        prev = s
    return suffix, "\n".join(lines)


def front_decode(suffix: str, text: str, count: int) -> list[str]:
    names, prev = [], ""
    for line in (text.split("\n") if count else []):
        k, rest = line.split(":", 1)
        prev = prev[: int(k)] + rest
        names.append(prev + suffix)
    if len(names) != count:
        raise ValueError(f"clip gives {len(names)} names, expected {count}")
    return names


def compact_entries(action, style, clip, start) -> dict:
    suffix, text = front_code(clip)
    return {"format": FORMAT, "action": runs(action), "style": runs(style), "start": runs(start),
            "clip_suffix": suffix, "clip": text}


def expand_entries(block, count: int) -> list[dict]:
    """The rows {action, style, clip, start} of a compact block (or of an older export's list)."""
    if isinstance(block, list):
        return block
    if block.get("format") != FORMAT:
        raise ValueError(f"film_bank.entries: unknown format {block.get('format')!r}")
    cols = (unrun(block["action"], count), unrun(block["style"], count),
            front_decode(block["clip_suffix"], block["clip"], count), unrun(block["start"], count))
    return [{"action": a, "style": s, "clip": c, "start": w} for a, s, c, w in zip(*cols)]
