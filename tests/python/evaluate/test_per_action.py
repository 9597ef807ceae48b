"""Each action of an evaluated model, from its metrics.json (umcvae.evaluate.per_action)."""
import json

import numpy as np
import pytest

from umcvae.evaluate.per_action import main, per_action


def _metrics():
    dyn = lambda w, a: {"wrists": w, "ankles": a, "skating": 0.1}
    return {"dataset": "tiny", "rows": [
        {"name": "real", "acc_by_action": {"walk": 1.0, "bow": 0.9},
         "dynamics": {"walk": dyn(5.0, 8.0), "bow": dyn(2.0, 1.0), "all": {"skating": 0.1}}},
        {"name": "umcvae", "acc_by_action": {"walk": 0.95, "bow": 0.4},
         "dynamics": {"walk": dyn(4.0, 6.0), "bow": dyn(1.0, 1.0), "all": {"skating": 0.2}}}]}


def test_each_action_is_scored_by_its_limb_against_real():
    rows = {r["action"]: r for r in per_action(_metrics(), {"walk": 40, "bow": 12})}
    assert rows["walk"]["limb"] == "ankles" and rows["walk"]["speed"] / rows["walk"]["speed_real"] == 0.75
    assert rows["bow"]["limb"] == "wrists" and rows["bow"]["acc"] == 0.4 and rows["bow"]["clips"] == 12


def test_metrics_without_per_action_accuracy_say_what_to_run():
    m = _metrics()
    del m["rows"][1]["acc_by_action"]
    with pytest.raises(ValueError, match="re-run `python -m umcvae.evaluate`"):
        per_action(m)


def test_the_command_fills_its_block_and_counts_training_clips(tmp_path):
    (tmp_path / "m.json").write_text(json.dumps(_metrics()))
    np.savez(tmp_path / "tiny.npz", action_names=np.array(["walk", "bow"]), action=np.array([0, 0, 1, 1]),
             split=np.array([0, 1, 0, 0]))
    doc = tmp_path / "r.md"
    doc.write_text("x\n<!-- per-action:start -->\nold\n<!-- per-action:end -->\n")
    assert main(["--metrics", str(tmp_path / "m.json"), "--data", str(tmp_path / "tiny.npz"), "--readme", str(doc)]) == 0
    text = doc.read_text()
    assert "old" not in text and "| bow | 2 | 40 (90) | wrists | 1.00 (2.00) | 0.50x |" in text
    assert "| walk | 1 | 95 (100) | ankles | 6.00 (8.00) | 0.75x |" in text
