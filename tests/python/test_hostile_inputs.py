"""Hostile inputs to the commands, as a new user would meet them: one row per case.

Every row runs a command (`python -m <module> <args>`) on a damaged, empty or wrong file and
expects exit status 2 and exactly one line on stderr, `error: <expected>...`: the path first, then
what is wrong and what was expected; no traceback, and nothing written. A new case is one row.
Placeholders in {braces} are the files the `hostile` fixture makes (or the row's empty `out`).
"""
import os
import shutil
import subprocess
import sys

import pytest
import torch

from umcvae.io_utils import CheckpointError

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
RELEASE = os.path.join(ROOT, "export", "checkpoints", "umcvae_bandai10.pt")
BANK = os.path.join(ROOT, "export", "checkpoints", "film_bank_bandai10.npz")
RECOGNIZER = os.path.join(ROOT, "export", "checkpoints", "recognizer_bandai10.pt")
PART2 = "Bandai-Namco-Research-Motiondataset-2"

# Three frames declared, one present (line 14).
TRUNCATED_BVH = """HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 3 Xrotation Yrotation Zrotation
  End Site
  {
    OFFSET 0 1 0
  }
}
MOTION
Frames: 3
Frame Time: 0.0333333
0 0 0
"""


class Payload:
    """Unpickling this runs exec(): a weights-only load must refuse it before that happens."""

    def __init__(self, marker):
        self.marker = marker

    def __reduce__(self):
        return exec, (f"open({self.marker!r}, 'w').close()",)


# (case, module, arguments, expected message after "error: ", run in a fresh process)
CASES = [
    ("empty checkpoint", "umcvae.export", ["--checkpoint", "{empty.pt}", "--out", "{out}"],
     "{empty.pt}: the file is empty, expected a UM-CVAE model checkpoint", False),
    ("truncated checkpoint", "umcvae.sample", ["--checkpoint", "{truncated.pt}", "--action", "walk", "--out", "{out}/s.png"],
     "{truncated.pt}: is truncated or damaged (its zip archive cannot be read), expected a UM-CVAE model checkpoint", False),
    ("text as a checkpoint", "umcvae.bank", ["--checkpoint", "{text.pt}", "--out", "{out}/bank.npz"],
     "{text.pt}: is not a torch checkpoint: it starts with b'not ', expected a UM-CVAE model checkpoint", False),
    ("pickle with a payload", "umcvae.export", ["--checkpoint", "{payload.pt}", "--out", "{out}"],
     "{payload.pt}: refused: it names the Python global exec, which a weights-only load does not rebuild", False),
    ("recognizer as a model", "umcvae.export", ["--checkpoint", RECOGNIZER, "--out", "{out}"],
     f"{RECOGNIZER}: is not a UM-CVAE model checkpoint (ValueError: unknown model config key(s)", False),
    ("FiLM bank as a checkpoint", "umcvae.export", ["--checkpoint", "{bank.pt}", "--out", "{out}"],
     "{bank.pt}: is a zip archive but not a torch checkpoint (no data.pkl)", False),
    ("damaged FiLM bank", "umcvae.sample", ["--bank", "{text.pt}", "--action", "walk", "--out", "{out}/s.png"],
     "{text.pt}: cannot be read as a FiLM bank .npz file", False),
    ("release where a run is expected", "umcvae.train", ["--release", "{run}", "--out", "{out}/r.pt"],
     "{run}/checkpoint.pt: is not a training run checkpoint (--release RUN_DIR): it lacks 'step', 'elapsed_s'", False),
    ("no run checkpoint", "umcvae.train", ["--release", "{out}/none", "--out", "{out}/r.pt"],
     "{out}/none/checkpoint.pt: no such file, expected a training run checkpoint", False),
    ("config not JSON", "umcvae.train", ["--config", "{bad.json}"],
     "{bad.json}: not valid JSON (Expecting property name enclosed in double quotes: line 1 column 2 (char 1))", False),
    ("config with a misspelt key", "umcvae.train", ["--config", "{unknown.json}"],
     "{unknown.json}: unknown train config key(s) ['batch_sise']", False),
    ("config: a step count as a string", "umcvae.train", ["--config", "{steps-str.json}"],
     '{steps-str.json}: train.max_steps is "5", expected a whole number', False),
    ("config: a fractional step count", "umcvae.train", ["--config", "{steps-frac.json}"],
     "{steps-frac.json}: train.max_steps is 5.7, expected a whole number", False),
    ("config: mirror \"no\"", "umcvae.train", ["--config", "{mirror-no.json}"],
     '{mirror-no.json}: train.mirror is "no", expected true or false', False),
    ("a rerun without --resume", "umcvae.train", ["--config", "{rerun.json}", "--runs", "{runs}"],
     "{run}: holds a run already (checkpoint.pt), refused to replace it: continue it with --resume, give a new --name, "
     "or start it afresh with --overwrite", False),
    ("config missing", "umcvae.train", ["--config", "{out}/none.json"], "{out}/none.json: No such file or directory", False),
    ("truncated BVH, two workers", "umcvae.data.prepare", ["--source", "{truncated-src}", "--cache", "{out}/cache", "--out", "{out}",
                                                           "--only", "bandai10", "--workers", "2"],
     "{truncated-src}/" + PART2 + "/data/dataset-2_walk_normal_001.bvh:14: truncated MOTION block: expected 3 frames, found 1", True),
    ("empty BVH", "umcvae.data.prepare", ["--source", "{empty-src}", "--cache", "{out}/cache", "--out", "{out}",
                                          "--only", "bandai10", "--workers", "1"],
     "{empty-src}/" + PART2 + "/data/dataset-2_run_active_001.bvh: the file is empty, expected a BVH file starting with 'HIERARCHY'", False),
    ("SMPL .npz with a pickled payload", "umcvae.body.from_smpl", ["{payload.npz}", "--out", "{out}/body.glb"],
     "{payload.npz}: key 'J_regressor' holds pickled Python objects, refused (loading them could run code)", False),
    ("SMPL .pkl with a payload", "umcvae.body.from_smpl", ["{payload.pkl}", "--out", "{out}/body.glb"],
     "{payload.pkl}: refused: it names the Python global builtins.exec", False),
    ("text named .pkl as SMPL", "umcvae.body.from_smpl", ["{text.pkl}", "--out", "{out}/body.glb"],
     "{text.pkl}: is not an SMPL model file (.npz of plain arrays, or SMPL's .pkl): it starts with b'not '", False),
    ("plain-dict .pkl as SMPL", "umcvae.body.from_smpl", ["{dict.pkl}", "--out", "{out}/body.glb"],
     "{dict.pkl}: lacks keys ['v_template', 'f', 'weights', 'J_regressor', 'kintree_table', 'shapedirs']", False),
    ("SMPL .npz claiming 10^7 x 10^7", "umcvae.body.from_smpl", ["{huge.npz}", "--out", "{out}/body.glb"],
     "{huge.npz}: key 'v_template' claims shape (10000000, 10000000)", False),
    ("20 GiB sparse file as SMPL", "umcvae.body.from_smpl", ["{sparse.npz}", "--out", "{out}/body.glb"],
     "{sparse.npz}: is 20 GiB, larger than any SMPL model file", False),
    ("SMPL --out a folder", "umcvae.body.from_smpl", ["{huge.npz}", "--out", "{out}"],
     "{out}: is a folder, expected the path of the .glb file to write", False),
    ("SMPL --betas 1", "umcvae.body.from_smpl", ["{huge.npz}", "--out", "{out}/body.glb", "--betas", "1"],
     "--betas: 1, expected a whole number >= 2", False),
    ("HumanAct12 pickle with a payload", "umcvae.data.humanact12", ["{payload.pkl}", "--out", "{out}/h.npz"],
     "{payload.pkl}: refused: it names the Python global builtins.exec", False),
]


def _smpl_files(d, files: dict) -> None:
    """SMPL model files a hostile user could give umcvae.body.from_smpl."""
    import pickle
    import zipfile

    import numpy as np
    for name in ("payload.npz", "payload.pkl", "text.pkl", "dict.pkl", "huge.npz", "sparse.npz"):
        files[name] = str(d / name)
    np.savez(files["payload.npz"], J_regressor=np.array([Payload(files["marker"])], dtype=object))
    with open(files["payload.pkl"], "wb") as f:
        pickle.dump({"J_regressor": Payload(files["marker"])}, f)
    with open(files["text.pkl"], "w") as f:
        f.write("not a model\n")
    with open(files["dict.pkl"], "wb") as f:
        pickle.dump({"a": np.zeros(3)}, f)
    with zipfile.ZipFile(files["huge.npz"], "w") as z, z.open("v_template.npy", "w") as f:
        np.lib.format.write_array_header_1_0(f, {"descr": "<f8", "fortran_order": False, "shape": (10**7, 10**7)})
    with open(files["sparse.npz"], "wb") as f:
        f.write(b"PK")
        f.truncate(20 * 2**30)


def _source(folder, name: str, text: str) -> str:
    data = folder / PART2 / "data"
    data.mkdir(parents=True)
    (data / name).write_text(text)
    return str(folder)


@pytest.fixture(scope="module")
def hostile(tmp_path_factory):
    d = tmp_path_factory.mktemp("hostile")
    files = {name: str(d / name) for name in ("empty.pt", "truncated.pt", "text.pt", "payload.pt", "bank.pt",
                                              "bad.json", "unknown.json")}
    open(files["empty.pt"], "wb").close()
    with open(RELEASE, "rb") as f:
        good = f.read()
    with open(files["truncated.pt"], "wb") as f:
        f.write(good[: len(good) // 2])
    with open(files["text.pt"], "w") as f:
        f.write("not a checkpoint\n")
    files["marker"] = str(d / "payload-ran")
    torch.save({"config": {}, "model": Payload(files["marker"])}, files["payload.pt"])
    shutil.copy(BANK, files["bank.pt"])
    with open(files["bad.json"], "w") as f:
        f.write("{not json")
    with open(files["unknown.json"], "w") as f:
        f.write('{"train": {"batch_sise": 3}}')
    for name, text in (("steps-str.json", '{"train": {"max_steps": "5"}}'), ("steps-frac.json", '{"train": {"max_steps": 5.7}}'),
                       ("mirror-no.json", '{"train": {"mirror": "no"}}'), ("rerun.json", '{"name": "run"}')):
        files[name] = str(d / name)
        with open(files[name], "w") as f:
            f.write(text)
    files["runs"] = str(d)
    _smpl_files(d, files)
    files["run"] = str(d / "run")
    os.makedirs(files["run"])
    shutil.copy(RELEASE, os.path.join(files["run"], "checkpoint.pt"))
    files["truncated-src"] = _source(d / "truncated-src", "dataset-2_walk_normal_001.bvh", TRUNCATED_BVH)
    files["empty-src"] = _source(d / "empty-src", "dataset-2_run_active_001.bvh", "")
    return files


def _fill(text: str, files: dict) -> str:
    for key, path in files.items():
        text = text.replace("{" + key + "}", path)
    return text


def _run(module: str, argv: list, fresh_process: bool, capsys) -> tuple[int, str]:
    if fresh_process:
        try:
            p = subprocess.run([sys.executable, "-m", module, *argv], cwd=ROOT, capture_output=True, text=True,
                               timeout=300)
        except subprocess.TimeoutExpired:
            pytest.fail(f"python -m {module} hung on a hostile input (killed after 300 s)")
        return p.returncode, p.stderr
    import importlib
    rc = importlib.import_module(module).main(argv)
    return rc, capsys.readouterr().err


@pytest.mark.parametrize("case, module, argv, expected, fresh_process", CASES, ids=[c[0] for c in CASES])
def test_hostile_input(case, module, argv, expected, fresh_process, hostile, tmp_path, capsys):
    files = {**hostile, "out": str(tmp_path / "out")}
    os.makedirs(files["out"])
    rc, err = _run(module, [_fill(a, files) for a in argv], fresh_process, capsys)
    want = "error: " + _fill(expected, files)
    assert rc == 2, err
    assert err.startswith(want) and err.count("\n") == 1, f"expected one line starting with\n{want}\ngot\n{err}"
    written = [os.path.join(r, f) for r, _, fs in os.walk(files["out"]) for f in fs]
    assert written == [], f"{case}: a failed command left {written}"
    assert not os.path.exists(hostile["marker"]), "loading the checkpoint ran its payload"


def test_debug_shows_the_traceback(hostile, tmp_path):
    from umcvae.export import main
    with pytest.raises(CheckpointError, match="the file is empty"):
        main(["--checkpoint", hostile["empty.pt"], "--out", str(tmp_path), "--debug"])
