import os

import pytest
import torch

torch.set_num_threads(1)  # the machine is shared with a training run

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
BODY_GLB = os.path.join(REPO, "public", "models", "body.glb")


@pytest.fixture(scope="session")
def body_bytes():
    with open(BODY_GLB, "rb") as f:
        return f.read()


@pytest.fixture(scope="session")
def body(body_bytes):
    from umcvae.body.asset import parse_body
    return parse_body(body_bytes)
