"""public/models/index.json: the models the page's menu lists (web/generator/modelIndex.ts).

`python -m umcvae.model_index [--models public/models]` rewrites it from the folders present;
`python -m umcvae.export` (the shipped model, bandai18, or `--row NAME`) rewrites it after every export.

Each model is a folder that `python -m umcvae.export` writes (manifest.json, decoder.onnx,
film_bank.bin, bank_map.bin, body.glb, metrics.json), listed in export/models.json: the shipped
model is the models folder itself (folder ""), the others and each equal-budget row of the
evaluation a sub-folder, git-ignored
(not committed: the tree's size limit) and built by the command its entry names. `built` says
whether the folder's manifest.json was there when the index was written; the page lists an
unbuilt model with its command instead of offering it. Any other sub-folder holding a manifest.json
(your own export: `python -m umcvae.export --out public/models/NAME`) is listed after them, by name.
Same folders, same bytes.
"""
import argparse
import functools
import json
import os
import re
import sys

from umcvae.io_utils import atomic_write_json

INDEX_FILE = "index.json"
SCHEMA = "umcvae-models/1"
REGISTRY = os.path.join(os.path.dirname(__file__), "..", "models.json")
MODELS_DIR = "public/models"
ABLATIONS_DIR = "export/checkpoints/ablations"

#: the evaluation's equal-budget rows, in the paper's words (umcvae.evaluate.table.ROW_TITLES)
ROWS = ("umcvae_equal_budget", "shipped_equal_budget", "wo_in", "wo_film", "wo_lr")
#: sub-folders of the models folder that are not models
NOT_MODELS = ("real_clips", "recognizer", "user", "local")  # "local": the page's id of a folder chosen in the browser
#: what the page accepts as a model's id and folder (web/generator/modelIndex.ts)
OWN_ID = re.compile(r"^[a-z0-9][a-z0-9_-]{0,63}$")


@functools.lru_cache(maxsize=1)
def project_models() -> dict:
    """export/models.json (read once): the default model's id and the entries of the models the
    project makes (the rows aside), in the menu's order."""
    with open(REGISTRY, encoding="utf-8") as f:
        return json.load(f)


def row_entry(name: str) -> dict:
    from umcvae.evaluate.table import ROW_TITLES
    if name not in ROWS:
        raise ValueError(f"--row {name}: not an equal-budget row; the rows are {', '.join(ROWS)}")
    return {"id": name, "label": ROW_TITLES[name], "folder": name, "committed": False,
            "detail": "a row of the evaluation's equal-budget table (docs/results.md), exported like the shipped model",
            "build": f"python -m umcvae.export --row {name}"}


def known_entries() -> list[dict]:
    """Every model the project makes, the shipped one first, the rows in the table's order."""
    return [dict(e) for e in project_models()["models"]] + [row_entry(n) for n in ROWS]


def sub_folders() -> set[str]:
    return {e["folder"] for e in known_entries() if e["folder"]}


def models_dir_of(out: str) -> str:
    """The models folder of an export's --out: its parent when --out is a known sub-folder or a
    folder beside the shipped model (your own export), else --out itself."""
    out = os.path.normpath(out)
    parent = os.path.dirname(out)
    beside = parent and os.path.exists(os.path.join(parent, INDEX_FILE))
    return parent if os.path.basename(out) in sub_folders() or beside else out


def own_entry(folder: str) -> dict:
    """A folder of your own export, listed by its name."""
    return {"id": folder, "label": f"{folder} (your own export)", "folder": folder, "committed": False,
            "detail": f"your own export in public/models/{folder} (git-ignored), not one the project makes",
            "build": f"python -m umcvae.export --out public/models/{folder} (with your checkpoint and bank)"}


def own_folders(models_dir: str) -> list[str]:
    """Sub-folders holding a manifest.json that are none of the project's models, sorted; a name
    the page cannot take (not lowercase letters, digits, "_" or "-") is left out."""
    known = sub_folders() | set(NOT_MODELS)
    names = sorted(n for n in os.listdir(models_dir) if n not in known
                   and os.path.isfile(os.path.join(models_dir, n, "manifest.json")))
    return [n for n in names if OWN_ID.match(n)][:40]


def build_index(models_dir: str) -> dict:
    entries = []
    for e in known_entries():
        built = os.path.exists(os.path.join(models_dir, e["folder"], "manifest.json"))
        entries.append({**e, "built": built})
    entries += [{**own_entry(n), "built": True} for n in own_folders(models_dir)]
    return {"schema": SCHEMA, "default": project_models()["default"], "models": entries}


def write_index(models_dir: str) -> str:
    """Rewrites index.json from the folders present (the same bytes for the same folders)."""
    path = os.path.join(models_dir, INDEX_FILE)
    atomic_write_json(path, build_index(models_dir))
    return path


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description="rewrite public/models/index.json from the model folders present")
    p.add_argument("--models", default=MODELS_DIR)
    args = p.parse_args(argv)
    if not os.path.isdir(args.models):
        print(f"error: {args.models}: no such folder", file=sys.stderr)
        return 2
    index = build_index(args.models)
    write_index(args.models)
    print(json.dumps({e["id"]: e["built"] for e in index["models"]}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
