"""Shared fixtures for the data tests: one torch thread, real Bandai clips from the cache or
from the archives in ../shared (only the needed members are extracted)."""
import tarfile
from pathlib import Path

import pytest
import torch

torch.set_num_threads(1)

REPO = Path(__file__).resolve().parents[3]
SHARED = REPO.parent / "shared" / "data" / "bandai-namco"
PART2 = "Bandai-Namco-Research-Motiondataset-2"
# A few real clips covering locomotion, turning and one-handed gestures.
REAL_CLIPS = (
    "dataset-2_walk_normal_001.bvh",
    "dataset-2_wave-right-hand_normal_001.bvh",
    "dataset-2_run_active_001.bvh",
    "dataset-2_walk-turn-left_elderly_001.bvh",
    "dataset-2_raise-up-left-hand_feminine_001.bvh",
)


@pytest.fixture(scope="session")
def real_clips(tmp_path_factory):
    """{name: Path} of REAL_CLIPS; skips when neither data/cache nor ../shared has the data."""
    cache = REPO / "data" / "cache" / PART2 / "data"
    if all((cache / n).is_file() for n in REAL_CLIPS):
        return {n: cache / n for n in REAL_CLIPS}
    archive = SHARED / f"{PART2}.tar.gz"
    if not archive.is_file():
        pytest.skip(f"no Bandai data: neither {cache} nor {archive}")
    out = tmp_path_factory.mktemp("bandai")
    wanted = {f"{PART2}/data/{n}" for n in REAL_CLIPS}
    with tarfile.open(archive, "r:gz") as tar:
        for member in tar:
            if member.name.lstrip("./") in wanted:
                tar.extract(member, out, filter="data")
    found = {n: p for n in REAL_CLIPS if (p := out / PART2 / "data" / n).is_file()}
    assert len(found) == len(REAL_CLIPS), f"missing in {archive}: {set(REAL_CLIPS) - set(found)}"
    return found
