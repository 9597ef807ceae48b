"""The inputs of decoder.onnx for onnxruntime: z [B, D], gamma and beta as per-frame schedules
[B, T, D] (the exported graph's form; a file exported before schedules existed takes [B, D]),
length [1] int64."""
import numpy as np


def takes_schedules(session) -> bool:
    """Whether the session's gamma input is a per-frame schedule [B, T, D]."""
    return len(next(i for i in session.get_inputs() if i.name == "gamma").shape) == 3


def decoder_feeds(session, z: np.ndarray, gamma: np.ndarray, beta: np.ndarray, frames: int) -> dict:
    """gamma, beta [B, D] (one clip: the same row every frame) or [B, T, D] -> the feed dict."""
    gamma, beta = np.asarray(gamma, np.float32), np.asarray(beta, np.float32)
    if takes_schedules(session) and gamma.ndim == 2:
        gamma, beta = (np.ascontiguousarray(np.broadcast_to(x[:, None, :], (len(x), frames, x.shape[1])))
                       for x in (gamma, beta))
    elif gamma.ndim == 3 and not takes_schedules(session):
        raise ValueError("this decoder.onnx takes one (gamma, beta) row per sample, not a per-frame schedule: "
                         "re-export it with python -m umcvae.export")
    return {"z": np.asarray(z, np.float32), "gamma": gamma, "beta": beta,
            "length": np.array([frames], dtype=np.int64)}
