"""The inputs of decoder.onnx for onnxruntime: z [B, D] and gamma and beta as per-frame schedules
[B, T, D] (one clip: its row on every frame), float32; the graph decodes the T frames on one clock."""
import numpy as np


def modulate(z: np.ndarray, gamma: np.ndarray, beta: np.ndarray) -> np.ndarray:
    """z' = gamma * z + beta (FiLM), float32."""
    return (np.asarray(gamma) * np.asarray(z) + np.asarray(beta)).astype(np.float32)


def decoder_feeds(z: np.ndarray, gamma: np.ndarray, beta: np.ndarray, frames: int) -> dict:
    """gamma, beta [B, D] (one clip: the same row every frame) or [B, T, D] -> the feed dict."""
    gamma, beta = np.asarray(gamma, np.float32), np.asarray(beta, np.float32)
    if gamma.ndim == 2:
        gamma, beta = (np.ascontiguousarray(np.broadcast_to(x[:, None, :], (len(x), frames, x.shape[1])))
                       for x in (gamma, beta))
    if gamma.shape[1] != frames or beta.shape != gamma.shape:
        raise ValueError(f"gamma and beta must be [B, {frames}, D] schedules, got {gamma.shape} and {beta.shape}")
    return {"z": np.ascontiguousarray(z, np.float32), "gamma": gamma, "beta": beta}
