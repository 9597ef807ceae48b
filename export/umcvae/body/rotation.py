"""Continuous 6D rotation representation (Zhou et al. 2019), torch and numpy.

Convention (umcvae.skeleton.ROT6D = "columns"): the 6 numbers are the first two COLUMNS of the
rotation matrix, first column first. Decoding is Gram-Schmidt.
"""
import numpy as np
import torch


def rot6d_to_matrix(x: torch.Tensor) -> torch.Tensor:
    """[..., 6] -> [..., 3, 3]; columns a1, a2 orthonormalised, third = a1 x a2."""
    a1, a2 = x[..., 0:3], x[..., 3:6]
    b1 = torch.nn.functional.normalize(a1, dim=-1, eps=1e-8)
    a2 = a2 - (b1 * a2).sum(-1, keepdim=True) * b1
    b2 = torch.nn.functional.normalize(a2, dim=-1, eps=1e-8)
    b3 = torch.cross(b1, b2, dim=-1)
    return torch.stack((b1, b2, b3), dim=-1)


def matrix_to_rot6d(m: torch.Tensor) -> torch.Tensor:
    """[..., 3, 3] -> [..., 6]: first column then second column."""
    return torch.cat((m[..., :, 0], m[..., :, 1]), dim=-1)


def rot6d_to_matrix_np(x: np.ndarray) -> np.ndarray:
    """numpy twin of rot6d_to_matrix (float64 inside)."""
    return rot6d_to_matrix(torch.from_numpy(np.asarray(x, dtype=np.float64))).numpy()


def matrix_to_rot6d_np(m: np.ndarray) -> np.ndarray:
    """numpy twin of matrix_to_rot6d."""
    m = np.asarray(m)
    return np.concatenate((m[..., :, 0], m[..., :, 1]), axis=-1)
