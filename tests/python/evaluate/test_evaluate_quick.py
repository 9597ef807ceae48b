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


def quick(data, folder, *extra) -> dict:
    from umcvae.evaluate.__main__ import main
    out = folder / "metrics.json"
    readme = folder / "README.md"
    readme.write_text("x\n<!-- metrics:start -->\nold\n<!-- metrics:end -->\n")
    assert main(["--quick", "--data", data, "--out", str(out), "--readme", str(readme),
                 "--models", os.path.join(ROOT, "public", "models"),
                 "--recognizer", os.path.join(ROOT, "export", "checkpoints", "recognizer_bandai10.pt"),
                 "--ablations", str(folder / "none"), "--long-clips", os.path.join(ROOT, "docs", "long_clips.json"),
                 *extra]) == 0
    assert readme.read_text().count("old") == 1, "--quick must not rewrite the README table"
    return json.loads(out.read_text())


@pytest.fixture(scope="module")
def two_workers(small_bandai10, tmp_path_factory):
    return quick(small_bandai10, tmp_path_factory.mktemp("w2"), "--workers", "2")


def test_quick_evaluation_runs_end_to_end(two_workers):
    result = two_workers
    assert result["protocol"]["workers"] == 2 and result["protocol"]["threads_per_worker"] >= 1
    names = [r["name"] for r in result["rows"]]
    # the committed manifest has a foot lock: the shipped row has it, and the decoder alone its own row
    assert names == ["real", "umcvae", "umcvae_no_lock"]
    assert set(result["missing_rows"]) == {"umcvae_equal_budget", "shipped_equal_budget", "wo_in", "wo_film", "wo_lr"}
    real, model, unlocked = result["rows"]
    assert model["foot_lock"] is True and "foot_lock" not in unlocked
    # the lock moves the root only: the limbs relative to the pelvis are the same, the skating less
    assert model["dynamics"]["walk"]["ankles"] == pytest.approx(unlocked["dynamics"]["walk"]["ankles"], rel=1e-4)
    assert model["dynamics"]["all"]["skating"] < 0.8 * unlocked["dynamics"]["all"]["skating"]
    for row in (real, model, unlocked):
        for key in ("fid_tr", "fid_te", "acc", "div", "mm"):
            assert row[key]["mean"] == row[key]["mean"], f"{row['name']}.{key} is NaN"
    # the committed length table is of the committed decoder: metrics.json keeps it
    manifest = json.load(open(os.path.join(ROOT, "public", "models", "manifest.json")))
    assert result["long_clips"]["protocol"]["decoder_sha256"] == manifest["files"][manifest["decoder"]["file"]]["sha256"]
    assert len(result["long_clips"]["windows"]) == 5
    # On real data the recognizer must do far better than chance (10 classes).
    assert real["acc"]["mean"] > 0.5


def test_the_numbers_do_not_depend_on_the_number_of_workers(small_bandai10, two_workers, tmp_path):
    """Every draw is keyed by its repetition, so one process on every core gives the same table
    (up to the float rounding of a different thread count)."""
    one = quick(small_bandai10, tmp_path, "--workers", "1")
    assert one["protocol"]["workers"] == 1
    for a, b in zip(one["rows"], two_workers["rows"]):
        assert a["name"] == b["name"]
        for key in ("fid_tr", "fid_te", "acc", "div", "mm"):
            assert a[key]["mean"] == pytest.approx(b[key]["mean"], rel=1e-3, abs=1e-4), (a["name"], key)
            assert a[key]["ci95"] == pytest.approx(b[key]["ci95"], rel=1e-2, abs=1e-4), (a["name"], key)


def test_bad_worker_count_is_refused(small_bandai10, tmp_path, capsys):
    from umcvae.evaluate.__main__ import main
    assert main(["--quick", "--data", small_bandai10, "--workers", "0"]) == 2
    assert "--workers must be >= 1" in capsys.readouterr().err


def test_the_full_evaluation_assembles_compliance_and_figures(small_bandai10, tmp_path):
    """The full path (figures, compliance, the README table) on the small set, one repetition and a
    3-step recognizer: what the 25-minute run does at its end, checked here in seconds."""
    from umcvae.evaluate.__main__ import main
    out, readme, docs = tmp_path / "metrics.json", tmp_path / "README.md", tmp_path / "docs"
    readme.write_text("x\n<!-- metrics:start -->\nold\n<!-- metrics:end -->\n")
    assert main(["--data", small_bandai10, "--out", str(out), "--readme", str(readme), "--docs", str(docs),
                 "--reps", "1", "--aug-steps", "3", "--ablations", str(tmp_path / "none"),
                 "--compliance", os.path.join(ROOT, "export", "checkpoints", "umcvae_bandai10.pt")]) == 0
    result = json.loads(out.read_text())
    assert [c["checkpoint"] for c in result["compliance"]] == ["umcvae_bandai10.pt"]
    fig = result["figures"]
    assert fig["variable_length"]["lengths"] == list(range(40, 121, 4))
    assert len(fig["variable_length"]["acc"]) == 21 and fig["variable_length"]["reps"] == 3
    assert 0 <= fig["augmentation"]["acc_real_only"] <= 1 and fig["augmentation"]["steps"] == 3
    for name in ("variable_length.png", "latent_space.png", "augmentation.png"):
        assert (docs / name).stat().st_size > 1000, name
    text = readme.read_text()
    assert "old" not in text and "UM-CVAE (shipped model" in text
