"""The committed parity fixture and body.glb are what the current code makes."""
import hashlib
import json
import os

import numpy as np
import pytest

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
BODY_GLB = os.path.join(REPO, "public", "models", "body.glb")

FIXTURE = os.path.join(REPO, "tests", "fixtures", "body", "skinning.json")


def test_fixture_matches_current_skinning(body_bytes):
    from umcvae.body.fixture import make_fixture
    with open(FIXTURE) as f:
        committed = json.load(f)
    assert committed["bodySha256"] == hashlib.sha256(body_bytes).hexdigest(), \
        "body.glb changed: rerun python -m umcvae.body.fixture"
    fresh = make_fixture(BODY_GLB)
    for key in ("poses", "shapes", "joints", "vertices"):
        assert np.allclose(committed[key], fresh[key], atol=1e-8), key
    assert committed["vertexIndices"] == fresh["vertexIndices"]


@pytest.mark.skipif(not os.environ.get("UMCVAE_TEST_BUILD"),
                    reason="set UMCVAE_TEST_BUILD=1 (needs export/requirements-body.txt, ~1 min)")
def test_rebuild_gives_the_committed_bytes(tmp_path, body_bytes):
    pytest.importorskip("anny")
    from umcvae.body.build import main
    out = tmp_path / "body.glb"
    main(["--out", str(out)])
    assert out.read_bytes() == body_bytes
