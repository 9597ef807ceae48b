"""`python -m umcvae.evaluate --quick` end to end on the committed model and recognizer, with a
small real set prepared from ../shared (12 clips per action)."""
import json
import os

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
SOURCE = os.path.join(os.path.dirname(ROOT), "shared", "data", "bandai-namco")


@pytest.fixture(scope="module")
def small_bandai10(tmp_path_factory):
    if not os.path.isdir(SOURCE):
        pytest.skip(f"motion data not found at {SOURCE}")
    from umcvae.data.prepare import main as prepare
    out = tmp_path_factory.mktemp("data")
    cache = os.path.join(ROOT, "data", "cache")
    assert prepare(["--only", "bandai10", "--per-action", "12", "--out", str(out), "--cache", cache]) == 0
    return str(out / "bandai10.npz")


def test_quick_evaluation_runs_end_to_end(small_bandai10, tmp_path):
    from umcvae.evaluate.__main__ import main
    out = tmp_path / "metrics.json"
    readme = tmp_path / "README.md"
    readme.write_text("x\n<!-- metrics:start -->\nold\n<!-- metrics:end -->\n")
    assert main(["--quick", "--data", small_bandai10, "--out", str(out), "--readme", str(readme),
                 "--models", os.path.join(ROOT, "public", "models"),
                 "--recognizer", os.path.join(ROOT, "export", "checkpoints", "recognizer_bandai10.pt"),
                 "--ablations", str(tmp_path / "none")]) == 0
    result = json.loads(out.read_text())
    names = [r["name"] for r in result["rows"]]
    assert names == ["real", "umcvae"]
    assert set(result["missing_rows"]) == {"umcvae_equal_budget", "wo_in", "wo_film", "wo_lr"}
    real, model = result["rows"]
    for row in (real, model):
        for key in ("fid_tr", "fid_te", "acc", "div", "mm"):
            assert row[key]["mean"] == row[key]["mean"], f"{row['name']}.{key} is NaN"
    # On real data the recognizer must do far better than chance (10 classes).
    assert real["acc"]["mean"] > 0.5
    assert readme.read_text().count("old") == 1, "--quick must not rewrite the README table"
