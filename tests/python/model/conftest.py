"""The small model the tests of umcvae.model share."""
import pytest
import torch

from umcvae.model import ModelConfig, UMCVAE


@pytest.fixture(scope="module")
def model():
    torch.manual_seed(0)
    return UMCVAE(ModelConfig(num_actions=5)).eval()
