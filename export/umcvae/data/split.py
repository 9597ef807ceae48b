"""Deterministic stratified train/test split."""
from __future__ import annotations

import zlib
from collections import defaultdict

import numpy as np

TEST_FRACTION = 0.2


def _rank(name: str):
    """Stable pseudo-random order: CRC32 of the name (same on every machine), name breaks ties."""
    return zlib.crc32(name.encode("utf-8")), name


def stratified_split(names, strata, groups, fraction: float = TEST_FRACTION) -> np.ndarray:
    """[C] int8, 1 = test, 0 = train.

    names   [C] unique clip names (they decide the draw, so a clip keeps its side whatever
            other clips the dataset holds)
    strata  [C] hashable: the unit whose test share is round(fraction * n), e.g. (part, action)
    groups  [C] hashable: sub-groups spread evenly within a stratum, e.g. the style
    Each group first gets floor(fraction * n_group) test clips; the stratum's remaining test
    places go to the groups with the largest remainders (ties by name hash). With one clip per
    group (dataset-1: one clip per content and style) this draws the styles themselves.
    """
    names = list(names)
    if len(set(names)) != len(names):
        raise ValueError("clip names must be unique")
    tree = defaultdict(lambda: defaultdict(list))
    for i, (s, g) in enumerate(zip(strata, groups)):
        tree[s][g].append(i)
    split = np.zeros(len(names), np.int8)
    for sub in tree.values():
        n = sum(len(v) for v in sub.values())
        quota = {g: int(np.floor(fraction * len(v))) for g, v in sub.items()}
        rest = int(round(fraction * n)) - sum(quota.values())
        order = sorted(sub, key=lambda g: (-(fraction * len(sub[g]) - quota[g]), _rank(str(g))))
        for g in order[:max(rest, 0)]:
            quota[g] += 1
        for g, idx in sub.items():
            ranked = sorted(idx, key=lambda i: _rank(names[i]))
            split[ranked[:quota[g]]] = 1
    return split
