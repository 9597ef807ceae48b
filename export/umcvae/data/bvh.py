"""BVH motion capture reader and forward kinematics.

A BVH file has a HIERARCHY (joints with OFFSET, CHANNELS, nested JOINT / End Site blocks) and a
MOTION block (frame count, frame time, one line of numbers per frame). This reader accepts:
  * channel lists of any length and order on any joint (Xposition ... Zrotation),
  * position channels on non-root joints (Bandai's files have them on every joint: they carry the
    bone offset per frame and, as the BVH convention says, REPLACE the OFFSET for that frame),
  * rotations in degrees, composed in the order the channels are listed: for
    "Zrotation Xrotation Yrotation" the local matrix is Rz @ Rx @ Ry (column vectors).

Every problem raises BVHError with "file:line: what was expected, what was found" (just
"file: ..." for problems of the whole file, such as an empty one). A leading UTF-8 byte-order
mark is accepted.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field

import numpy as np

from umcvae.errors import InputError

CHANNEL_NAMES = ("Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation")


class BVHError(InputError):
    """Malformed BVH input; the message names the file, the line (None: the whole file) and what
    was expected. Picklable, so a worker process can report it (umcvae.data.prepare)."""

    def __init__(self, path: str, line: int | None, message: str):
        super().__init__(path if line is None else f"{path}:{line}", message)
        self.path, self.line, self.message = str(path), line, message

    def __reduce__(self):
        return type(self), (self.path, self.line, self.message)


@dataclass
class BVHMotion:
    """One parsed BVH clip. J joints (End Sites are not joints), T frames; lengths in file units.

    names        [J] joint names, parents before children (file order)
    parents      [J] int64, index of the parent joint, -1 for the root
    offsets      [J, 3] OFFSET of each joint in its parent's frame
    end_sites    [J, 3] End Site offset in the joint's frame (NaN where the joint has none)
    channels     [J] tuple of channel names per joint, in file order
    rotations    [T, J, 3, 3] local rotation matrices (parent <- joint)
    translations [T, J, 3] local translation of each joint in its parent's frame per frame
                 (position channels where present, else OFFSET)
    frame_time   seconds per frame
    """

    path: str
    names: list[str]
    parents: np.ndarray
    offsets: np.ndarray
    end_sites: np.ndarray
    channels: list[tuple[str, ...]]
    rotations: np.ndarray
    translations: np.ndarray
    frame_time: float
    _index: dict = field(default_factory=dict, repr=False)

    @property
    def num_frames(self) -> int:
        return self.rotations.shape[0]

    @property
    def fps(self) -> float:
        """1 / frame_time, snapped to a whole number within 1e-4: files write 1/30 s as
        0.0333333, and 30.00003 fps would lose the last frame when resampling."""
        fps = 1.0 / self.frame_time
        return float(round(fps)) if abs(fps - round(fps)) < 1e-4 * fps else fps

    def index(self, name: str) -> int:
        """Joint index by name (KeyError naming the file if absent)."""
        if not self._index:
            self._index.update({n: i for i, n in enumerate(self.names)})
        try:
            return self._index[name]
        except KeyError:
            raise KeyError(f"{self.path}: no joint named {name!r}") from None

    def global_transforms(self) -> tuple[np.ndarray, np.ndarray]:
        """Forward kinematics: ([T, J, 3, 3] global rotations, [T, J, 3] global positions)."""
        return forward_kinematics(self.parents, self.rotations, self.translations)

    def global_positions(self) -> np.ndarray:
        """[T, J, 3] world positions of the joints (file units)."""
        return self.global_transforms()[1]


def axis_rotation(axis: str, degrees: np.ndarray) -> np.ndarray:
    """Rotations about a principal axis 'X', 'Y' or 'Z': [...] degrees -> [..., 3, 3]."""
    a = np.deg2rad(np.asarray(degrees, dtype=np.float64))
    c, s = np.cos(a), np.sin(a)
    one, zero = np.ones_like(a), np.zeros_like(a)
    if axis == "X":
        rows = ((one, zero, zero), (zero, c, -s), (zero, s, c))
    elif axis == "Y":
        rows = ((c, zero, s), (zero, one, zero), (-s, zero, c))
    elif axis == "Z":
        rows = ((c, -s, zero), (s, c, zero), (zero, zero, one))
    else:
        raise ValueError(f"unknown axis {axis!r}")
    return np.stack([np.stack(r, axis=-1) for r in rows], axis=-2)


def forward_kinematics(parents, local_rot: np.ndarray, local_trans: np.ndarray):
    """Global transforms of a joint tree whose parents come before their children.

    parents [J]; local_rot [T, J, 3, 3]; local_trans [T, J, 3] (or [J, 3], broadcast).
    Returns (global_rot [T, J, 3, 3], global_pos [T, J, 3]):
      G_j = G_parent @ L_j,   p_j = p_parent + G_parent @ t_j   (root: G = L, p = t).
    """
    local_rot = np.asarray(local_rot, dtype=np.float64)
    T, J = local_rot.shape[:2]
    local_trans = np.broadcast_to(np.asarray(local_trans, dtype=np.float64), (T, J, 3))
    g_rot = np.empty_like(local_rot)
    g_pos = np.empty((T, J, 3))
    for j, p in enumerate(parents):
        if p < 0:
            g_rot[:, j] = local_rot[:, j]
            g_pos[:, j] = local_trans[:, j]
        else:
            if p >= j:
                raise ValueError(f"joint {j}'s parent {p} does not come before it")
            g_rot[:, j] = g_rot[:, p] @ local_rot[:, j]
            g_pos[:, j] = g_pos[:, p] + np.einsum("tab,tb->ta", g_rot[:, p], local_trans[:, j])
    return g_rot, g_pos


class _Tokens:
    """Whitespace tokens of the HIERARCHY with their 1-based line numbers."""

    def __init__(self, path: str, lines: list[str]):
        self.path = path
        self.items: list[tuple[str, int]] = []
        for n, line in enumerate(lines, start=1):
            for tok in line.split():
                self.items.append((tok, n))
        self.pos = 0
        self.last_line = len(lines)

    def peek(self) -> tuple[str, int] | None:
        return self.items[self.pos] if self.pos < len(self.items) else None

    def next(self, expected: str) -> tuple[str, int]:
        item = self.peek()
        if item is None:
            raise BVHError(self.path, self.last_line, f"unexpected end of file, expected {expected}")
        self.pos += 1
        return item

    def expect(self, word: str) -> int:
        tok, line = self.next(f"'{word}'")
        if tok != word:
            raise BVHError(self.path, line, f"expected '{word}', found '{tok}'")
        return line

    def number(self, what: str) -> float:
        tok, line = self.next(what)
        try:
            return float(tok)
        except ValueError:
            raise BVHError(self.path, line, f"expected a number ({what}), found '{tok}'") from None

    def integer(self, what: str) -> int:
        tok, line = self.next(what)
        if not re.fullmatch(r"[+-]?\d+", tok):
            raise BVHError(self.path, line, f"expected an integer ({what}), found '{tok}'")
        return int(tok)


def _parse_joint(tk: _Tokens, name: str, parent: int, out: dict) -> None:
    """Parse '{ OFFSET .. CHANNELS .. (JOINT|End Site)* }' after the joint's name."""
    j = len(out["names"])
    out["names"].append(name)
    out["parents"].append(parent)
    out["end_sites"].append([np.nan] * 3)
    tk.expect("{")
    tk.expect("OFFSET")
    out["offsets"].append([tk.number(f"OFFSET of {name}") for _ in range(3)])
    channels: tuple[str, ...] = ()
    item = tk.peek()
    if item is not None and item[0] == "CHANNELS":
        tk.next("CHANNELS")
        count = tk.integer(f"channel count of {name}")
        if count < 0 or count > 6:
            raise BVHError(tk.path, item[1], f"expected 0 to 6 channels for {name}, found {count}")
        names = []
        for _ in range(count):
            tok, line = tk.next(f"a channel name of {name}")
            if tok not in CHANNEL_NAMES:
                raise BVHError(tk.path, line, f"unknown channel name '{tok}' for {name}, "
                               f"expected one of {', '.join(CHANNEL_NAMES)}")
            if tok in names:
                raise BVHError(tk.path, line, f"channel '{tok}' listed twice for {name}")
            names.append(tok)
        channels = tuple(names)
    out["channels"].append(channels)
    while True:
        tok, line = tk.next(f"'JOINT', 'End Site' or '}}' closing {name}")
        if tok == "}":
            return
        if tok == "JOINT":
            child, _ = tk.next("a joint name")
            _parse_joint(tk, child, j, out)
        elif tok == "End":
            tk.expect("Site")
            tk.expect("{")
            tk.expect("OFFSET")
            out["end_sites"][j] = [tk.number(f"End Site OFFSET of {name}") for _ in range(3)]
            tk.expect("}")
        else:
            raise BVHError(tk.path, line, f"expected 'JOINT', 'End Site' or '}}' in {name}, "
                           f"found '{tok}'")


def _motion_header(path: str, lines: list[str], start: int) -> tuple[int, float, int]:
    """Parse 'Frames: N' and 'Frame Time: dt' after MOTION; returns (N, dt, first data line idx)."""
    i = start

    def next_nonempty(what: str) -> int:
        nonlocal i
        while i < len(lines) and not lines[i].strip():
            i += 1
        if i >= len(lines):
            raise BVHError(path, len(lines), f"truncated MOTION block: expected {what}")
        i += 1
        return i - 1

    k = next_nonempty("'Frames: N'")
    m = re.fullmatch(r"\s*Frames:\s*(\S+)\s*", lines[k])
    if not m:
        raise BVHError(path, k + 1, f"expected 'Frames: N', found '{lines[k].strip()}'")
    if not re.fullmatch(r"\d+", m.group(1)):
        raise BVHError(path, k + 1, f"expected an integer frame count, found '{m.group(1)}'")
    n = int(m.group(1))
    if n == 0:
        raise BVHError(path, k + 1, "expected at least one frame, found 'Frames: 0'")
    k = next_nonempty("'Frame Time: seconds'")
    m = re.fullmatch(r"\s*Frame Time:\s*(\S+)\s*", lines[k])
    if not m:
        raise BVHError(path, k + 1, f"expected 'Frame Time: seconds', found '{lines[k].strip()}'")
    try:
        dt = float(m.group(1))
    except ValueError:
        raise BVHError(path, k + 1, f"expected a number of seconds, found '{m.group(1)}'") from None
    if not dt > 0:
        raise BVHError(path, k + 1, f"expected a positive frame time, found {dt}")
    return n, dt, i


def _motion_values(path: str, lines: list[str], first: int, n: int, width: int) -> np.ndarray:
    """[n, width] float64 from the frame lines; checks counts and numbers line by line."""
    data_lines = [ln for ln in lines[first:]]
    # Trailing blank lines are harmless; blank lines inside the block are not frames.
    rows = [(first + k + 1, ln) for k, ln in enumerate(data_lines) if ln.strip()]
    if len(rows) < n:
        last = rows[-1][0] if rows else len(lines)
        raise BVHError(path, last, f"truncated MOTION block: expected {n} frames, found {len(rows)}")
    if len(rows) > n:
        raise BVHError(path, rows[n][0], f"expected {n} frames (Frames: {n}), found more lines")
    for lineno, ln in rows:
        count = len(ln.split())
        if count != width:
            raise BVHError(path, lineno, f"expected {width} values in the frame, found {count}")
    text = " ".join(ln for _, ln in rows)
    try:
        values = np.array(text.split(), dtype=np.float64)
    except ValueError:
        for lineno, ln in rows:  # slow path, only to name the offending line
            for tok in ln.split():
                try:
                    float(tok)
                except ValueError:
                    raise BVHError(path, lineno, f"expected a number, found '{tok}'") from None
        raise
    if not np.all(np.isfinite(values)):
        bad = int(np.argmax(~np.isfinite(values))) // width
        raise BVHError(path, rows[bad][0], "expected finite numbers, found nan/inf")
    return values.reshape(n, width)


def parse_bvh_text(text: str, path: str = "<string>") -> BVHMotion:
    """Parse BVH text; path is only used in error messages and stored on the result."""
    text = text.removeprefix("\ufeff")  # a byte-order mark some editors write
    if not text.strip():
        raise BVHError(path, None, "the file is empty, expected a BVH file starting with 'HIERARCHY'")
    lines = text.splitlines()
    motion_at = next((k for k, ln in enumerate(lines) if ln.strip() == "MOTION"), None)
    if motion_at is None:
        raise BVHError(path, len(lines), "expected a 'MOTION' line after the HIERARCHY, found none")
    tk = _Tokens(path, lines[:motion_at])
    tk.expect("HIERARCHY")
    out = {k: [] for k in ("names", "parents", "offsets", "end_sites", "channels")}
    tok, line = tk.next("'ROOT'")
    if tok != "ROOT":
        raise BVHError(path, line, f"expected 'ROOT', found '{tok}'")
    root, _ = tk.next("the root joint's name")
    _parse_joint(tk, root, -1, out)
    extra = tk.peek()
    if extra is not None:
        what = "unbalanced braces: '}' without a matching '{'" if extra[0] == "}" else \
            f"expected 'MOTION' after the root joint's closing brace, found '{extra[0]}'"
        raise BVHError(path, extra[1], what)
    n, dt, first = _motion_header(path, lines, motion_at + 1)
    widths = [len(c) for c in out["channels"]]
    values = _motion_values(path, lines, first, n, sum(widths))

    J = len(out["names"])
    offsets = np.asarray(out["offsets"], dtype=np.float64)
    rot = np.broadcast_to(np.eye(3), (n, J, 3, 3)).copy()
    trans = np.broadcast_to(offsets, (n, J, 3)).copy()
    col = 0
    for j, chans in enumerate(out["channels"]):
        for c in chans:
            v = values[:, col]
            col += 1
            if c.endswith("position"):
                trans[:, j, "XYZ".index(c[0])] = v
            else:
                # Channels listed left to right multiply left to right: R = R_c1 @ R_c2 @ R_c3.
                rot[:, j] = rot[:, j] @ axis_rotation(c[0], v)
    return BVHMotion(path=path, names=out["names"], parents=np.asarray(out["parents"], np.int64),
                     offsets=offsets, end_sites=np.asarray(out["end_sites"], np.float64),
                     channels=out["channels"], rotations=rot, translations=trans, frame_time=dt)


def read_bvh(path) -> BVHMotion:
    """Read a BVH file (see parse_bvh_text)."""
    path = str(path)
    with open(path, "rb") as f:
        raw = f.read()
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as e:
        line = raw.count(b"\n", 0, e.start) + 1
        raise BVHError(path, line, f"expected UTF-8/ASCII text, found byte 0x{raw[e.start]:02x}") from None
    return parse_bvh_text(text, path)
