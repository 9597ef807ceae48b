"""The four numbers of the action-conditioned motion protocol (Action2Motion / ACTOR / UM-CVAE).

All functions take recognizer features (the 30-d tanh layer) as float64 numpy arrays.
"""
import numpy as np
from scipy import linalg


def gaussian_fit(features: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """features [N, D] -> (mean [D], covariance [D, D])."""
    features = np.asarray(features, dtype=np.float64)
    if features.ndim != 2 or features.shape[0] < 2:
        raise ValueError(f"gaussian_fit needs [N>=2, D] features, got shape {features.shape}")
    return features.mean(axis=0), np.cov(features, rowvar=False)


def frechet_distance(feat_a: np.ndarray, feat_b: np.ndarray) -> float:
    """FID between Gaussian fits of two feature sets [Na, D], [Nb, D]."""
    mu_a, cov_a = gaussian_fit(feat_a)
    mu_b, cov_b = gaussian_fit(feat_b)
    covmean = linalg.sqrtm(cov_a @ cov_b)
    if not np.isfinite(covmean).all():
        # sqrtm of a near-singular product: regularise both covariances, as is customary.
        eps = np.eye(cov_a.shape[0]) * 1e-6
        covmean = linalg.sqrtm((cov_a + eps) @ (cov_b + eps))
    covmean = np.real(covmean)
    diff = mu_a - mu_b
    return float(diff @ diff + np.trace(cov_a) + np.trace(cov_b) - 2.0 * np.trace(covmean))


def accuracy(logits: np.ndarray, labels: np.ndarray) -> float:
    """Fraction of samples whose arg-max class is the requested label."""
    return float((np.asarray(logits).argmax(axis=1) == np.asarray(labels)).mean())


def diversity(features: np.ndarray, rng: np.random.Generator, pairs: int = 200) -> float:
    """Mean distance between `pairs` random pairs drawn from all samples."""
    n = len(features)
    if n < 2:
        raise ValueError("diversity needs at least 2 samples")
    i = rng.integers(0, n, size=pairs)
    j = rng.integers(0, n, size=pairs)
    return float(np.linalg.norm(features[i] - features[j], axis=1).mean())


def multimodality(features: np.ndarray, labels: np.ndarray, rng: np.random.Generator,
                  pairs: int = 20) -> float:
    """Mean distance of `pairs` random pairs within each action, averaged over actions."""
    per_action = []
    for action in np.unique(labels):
        members = features[labels == action]
        if len(members) < 2:
            continue
        i = rng.integers(0, len(members), size=pairs)
        j = rng.integers(0, len(members), size=pairs)
        per_action.append(np.linalg.norm(members[i] - members[j], axis=1).mean())
    if not per_action:
        raise ValueError("multimodality needs an action with at least 2 samples")
    return float(np.mean(per_action))


def mean_ci95(values) -> dict:
    """{"mean", "ci95"} with ci95 = 1.96 * std / sqrt(n), the papers' convention."""
    values = np.asarray(values, dtype=np.float64)
    return {"mean": float(values.mean()), "ci95": float(1.96 * values.std() / np.sqrt(len(values)))}
