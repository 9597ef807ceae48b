import numpy as np
import pytest

from umcvae.evaluate import metrics


def test_frechet_distance_of_identical_sets_is_zero_and_grows_with_shift():
    rng = np.random.default_rng(0)
    a = rng.normal(size=(500, 8))
    assert metrics.frechet_distance(a, a) == pytest.approx(0.0, abs=1e-6)
    shifted = a + np.array([3.0] + [0.0] * 7)
    # Same covariance, mean moved by 3 along one axis: FID = 3^2.
    assert metrics.frechet_distance(a, shifted) == pytest.approx(9.0, rel=1e-6)


def test_frechet_distance_matches_closed_form_for_scaled_gaussians():
    rng = np.random.default_rng(1)
    a = rng.normal(size=(20000, 3))
    b = 2.0 * rng.normal(size=(20000, 3))
    # For N(0, I) vs N(0, 4I) in 3-D: tr(I) + tr(4I) - 2 tr(2I) = 3 + 12 - 12 = 3.
    assert metrics.frechet_distance(a, b) == pytest.approx(3.0, rel=0.05)


def test_accuracy_diversity_multimodality():
    logits = np.array([[0.9, 0.1], [0.2, 0.8], [0.7, 0.3]])
    assert metrics.accuracy(logits, np.array([0, 1, 1])) == pytest.approx(2 / 3)
    rng = np.random.default_rng(2)
    tight = rng.normal(scale=0.01, size=(100, 4))
    wide = rng.normal(scale=1.0, size=(100, 4))
    assert metrics.diversity(wide, rng) > 50 * metrics.diversity(tight, rng)
    labels = np.repeat([0, 1], 50)
    separated = np.concatenate([tight[:50], tight[50:] + 10.0])
    # Two tight clusters far apart: diverse overall, but not within an action.
    assert metrics.multimodality(separated, labels, rng) < 0.1 < metrics.diversity(separated, rng)


def test_mean_ci95():
    out = metrics.mean_ci95([1.0, 3.0])
    assert out["mean"] == 2.0
    assert out["ci95"] == pytest.approx(1.96 * 1.0 / np.sqrt(2))
