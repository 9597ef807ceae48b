"""umcvae.model_index: the model menu's index, rewritten from the folders present."""
import json
import os

from umcvae import model_index
from umcvae.model_index import ROWS, build_index, models_dir_of, write_index

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MODELS = os.path.join(ROOT, "public", "models")


def test_index_lists_the_shipped_model_bandai18_and_every_row(tmp_path):
    index = build_index(str(tmp_path))
    ids = [e["id"] for e in index["models"]]
    assert ids == ["bandai10", "bandai18", *ROWS]
    assert index["default"] == "bandai10"
    assert not any(e["built"] for e in index["models"])
    rows = [e for e in index["models"] if e["id"] in ROWS]
    assert all(e["build"] == f"python -m umcvae.export --row {e['id']}" and not e["committed"] for e in rows)


def test_built_follows_the_folders_present_and_the_bytes_are_stable(tmp_path):
    (tmp_path / "manifest.json").write_text("{}")
    (tmp_path / "wo_in").mkdir()
    (tmp_path / "wo_in" / "manifest.json").write_text("{}")
    path = write_index(str(tmp_path))
    first = open(path, "rb").read()
    built = {e["id"]: e["built"] for e in json.loads(first)["models"]}
    assert built["bandai10"] and built["wo_in"] and not built["wo_lr"]
    write_index(str(tmp_path))
    assert open(path, "rb").read() == first


def test_a_sub_folder_export_writes_the_index_of_its_models_folder():
    assert models_dir_of("public/models/bandai18") == os.path.normpath("public/models")
    assert models_dir_of("public/models/wo_in/") == os.path.normpath("public/models")
    assert models_dir_of("public/models") == os.path.normpath("public/models")


def test_your_own_export_is_listed_by_its_folder(tmp_path):
    (tmp_path / "manifest.json").write_text("{}")
    write_index(str(tmp_path))
    for name in ("mine", "real_clips", "Bad Name", "empty", "local"):
        (tmp_path / name).mkdir()
    for name in ("mine", "real_clips", "Bad Name", "local"):  # "local": the page's id of a chosen folder
        (tmp_path / name / "manifest.json").write_text("{}")
    index = build_index(str(tmp_path))
    own = [e for e in index["models"] if e["id"] not in {k["id"] for k in model_index.known_entries()}]
    assert [(e["id"], e["folder"], e["built"], e["committed"]) for e in own] == [("mine", "mine", True, False)]
    assert "--out public/models/mine" in own[0]["build"]
    # its export rewrites the index of the models folder beside it, not one of its own
    assert models_dir_of(str(tmp_path / "mine")) == str(tmp_path)


def test_the_committed_index_is_the_command_output():
    with open(os.path.join(MODELS, "index.json")) as f:
        committed = json.load(f)
    now = build_index(MODELS)
    # rows built in this checkout (git-ignored) may be marked built here; the committed entries are the same otherwise
    known = {e["id"] for e in model_index.known_entries()}  # your own exports here are not committed
    strip = lambda idx: [{k: v for k, v in e.items() if k != "built"} for e in idx["models"] if e["id"] in known]
    assert strip(committed) == strip(now)
    assert committed["models"][0]["built"] is True


def test_the_command_refuses_a_missing_folder(tmp_path, capsys):
    assert model_index.main(["--models", str(tmp_path / "nope")]) == 2
    assert "no such folder" in capsys.readouterr().err
