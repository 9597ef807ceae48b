"""The per-repetition values of one row and their summary (umcvae.evaluate.protocol)."""
import numpy as np
import pytest

from umcvae.evaluate.protocol import accuracy_by_action, summarise


def test_accuracy_by_action_scores_each_action_on_its_own_samples():
    labels = np.array([0, 0, 0, 0, 2, 2])
    logits = np.eye(3)[[0, 0, 1, 0, 2, 0]]  # action 0: 3 of 4 right, action 2: 1 of 2
    assert accuracy_by_action(logits, labels, ["walk", "run", "bow"]) == {"walk": 0.75, "bow": 0.5}


def test_summarise_averages_the_per_action_accuracy_over_the_repetitions():
    rep = {"fid_tr": 1.0, "fid_te": 1.0, "acc": 0.5, "div": 6.0, "mm": 0.7}
    out = summarise([{**rep, "acc_by_action": {"walk": 1.0, "bow": 0.2}},
                     {**rep, "acc_by_action": {"walk": 0.5, "bow": 0.4}}])
    assert out["acc_by_action"] == pytest.approx({"walk": 0.75, "bow": 0.3})
    assert "acc_by_action" not in summarise([rep, rep])  # older per-repetition values have none
