"""The FiLM bank as a map (issue 35): each bank entry as a point in 2D, the first two principal
components of its (gamma, beta) row, for the page's "see inside" view.

`python -m umcvae.bank_map [--models public/models]` maps the bank the page ships (film_bank.bin as
manifest.json describes it), writes bank_map.bin beside it and names it in the manifest;
`python -m umcvae.export` does the same as part of every export, so both give the same bytes.

bank_map.bin: float32 little-endian, row-major [count, 2], entry i's (x, y) in the units of the
rows (the projection is length-preserving), rounded to 1e-4 so that another BLAS gives the
same bytes. Each axis's sign is fixed: its largest loading is positive.
"""
from __future__ import annotations

import argparse
import json
import os
import sys

import numpy as np

from umcvae.cli import command
from umcvae.io_utils import atomic_write_bytes, atomic_write_json, sha256_file

MAP_FILE = "bank_map.bin"
ROUND = 1e-4


def principal_map(rows: np.ndarray) -> tuple[np.ndarray, list[float]]:
    """rows [N, D] -> (coordinates [N, 2] float32, share of the variance along each axis)."""
    x = np.asarray(rows, dtype=np.float64)
    if x.ndim != 2 or len(x) < 2 or not np.isfinite(x).all():
        raise ValueError(f"the bank map needs a finite [N >= 2, D] array, got shape {x.shape}")
    centred = x - x.mean(axis=0)
    _, s, vt = np.linalg.svd(centred, full_matrices=False)
    axes = vt[:2]
    if len(axes) < 2:
        axes = np.vstack([axes, np.zeros_like(axes[0])])
    for k in range(2):
        if axes[k][np.argmax(np.abs(axes[k]))] < 0:
            axes[k] = -axes[k]
    coords = np.round(centred @ axes.T / ROUND) * ROUND
    total = float((s ** 2).sum())
    share = [round(float(s[k] ** 2) / total, 4) if total > 0 and k < len(s) else 0.0 for k in range(2)]
    return coords.astype("<f4"), share


def write_bank_map(folder: str, rows: np.ndarray) -> tuple[dict, dict]:
    """Writes folder/bank_map.bin for the bank rows as the page decodes them; returns the
    manifest's `bank_map` section and the file's `files` entry."""
    coords, share = principal_map(rows)
    path = os.path.join(folder, MAP_FILE)
    atomic_write_bytes(path, coords.tobytes(order="C"))
    section = {"file": MAP_FILE, "dtype": "float32", "count": int(len(coords)), "dims": 2, "method": "pca",
               "variance": share,
               "layout": "row-major [count, 2], little-endian: each bank entry's (gamma, beta) row on the "
                         "bank's first two principal components (umcvae.bank_map)"}
    return section, {"bytes": os.path.getsize(path), "sha256": sha256_file(path)}


def with_bank_map(manifest: dict, section: dict, info: dict) -> dict:
    """The manifest with `bank_map` after `film_bank` and its file in `files` (replacing any)."""
    out = {}
    for key, value in manifest.items():
        if key == "bank_map":
            continue
        out[key] = value
        if key == "film_bank":
            out["bank_map"] = section
    out.setdefault("bank_map", section)
    out["files"] = {**{k: v for k, v in manifest.get("files", {}).items() if k != section["file"]}, section["file"]: info}
    return out


def shipped_rows(folder: str, manifest: dict) -> np.ndarray:
    """The bank rows as the page reads them from film_bank.bin."""
    bank = manifest["film_bank"]
    dtype = {"float16": "<f2", "float32": "<f4"}[bank["dtype"]]
    values = np.fromfile(os.path.join(folder, bank["file"]), dtype=dtype)
    if values.size != bank["count"] * bank["dim"]:
        raise ValueError(f"{os.path.join(folder, bank['file'])}: {values.size} values, the manifest says "
                         f"{bank['count']} x {bank['dim']}")
    return values.astype(np.float32).reshape(bank["count"], bank["dim"])


@command
def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--models", default="public/models", help="the folder of manifest.json and film_bank.bin")
    args = p.parse_args(argv)
    manifest_path = os.path.join(args.models, "manifest.json")
    with open(manifest_path) as f:
        manifest = json.load(f)
    section, info = write_bank_map(args.models, shipped_rows(args.models, manifest))
    atomic_write_json(manifest_path, with_bank_map(manifest, section, info))
    print(json.dumps({"file": os.path.join(args.models, MAP_FILE), "count": section["count"],
                      "variance": section["variance"], "bytes": info["bytes"]}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
