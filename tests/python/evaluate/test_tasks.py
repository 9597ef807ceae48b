"""evaluate.tasks: the costliest tasks go first, an unknown task is refused, labels are readable
(the pool itself runs in test_evaluate_quick, with 1 and 2 workers)."""
import numpy as np
import pytest

from umcvae.evaluate import tasks as T
from umcvae.evaluate.protocol import RealData


def test_costliest_kinds_first_and_readable_labels(monkeypatch):
    seen = []

    class Ctx:
        def __init__(self, settings):
            pass

    monkeypatch.setattr(T, "Context", Ctx)
    monkeypatch.setattr(T, "run_task", lambda ctx, task: seen.append(task) or len(seen))
    jobs = [("varlen", 40), ("rep", 0, ("real", "umcvae")), ("latent", "x.png"), ("aug", True), ("compliance", "c.pt")]
    lines = []
    done = T.run_tasks(jobs, settings=None, workers=1, log=lambda line, **_: lines.append(line))
    assert [t[0] for t in seen] == ["aug", "rep", "compliance", "varlen", "latent"]
    assert set(done) == set(jobs) and len(lines) == 5
    assert '"task": "rep 0"' in lines[1] and '"done": "2/5"' in lines[1]


def test_unknown_task_is_refused():
    with pytest.raises(ValueError, match="unknown evaluation task"):
        T.run_task(type("Ctx", (), {"settings": None})(), ("fid-of-everything",))


def test_quick_subset_keeps_at_most_n_clips_per_action():
    action = np.repeat(np.arange(3), 10)
    real = RealData(frames=np.zeros((1, 147), np.float32), clip_start=np.zeros(30, int), clip_length=np.ones(30, int),
                    action=action, train=np.arange(0, 30, 2), test=np.arange(1, 30, 2))
    T.subset(real, 4, np.random.default_rng(0))
    assert np.bincount(action[real.train]).tolist() == [4, 4, 4]
    assert np.bincount(action[real.test]).tolist() == [2, 2, 2]
    assert (np.diff(real.train) > 0).all()
