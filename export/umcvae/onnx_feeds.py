"""The inputs of decoder.onnx for onnxruntime: z [B, D], gamma and beta as per-frame schedules
[B, T, D] (the exported graph's form; a file exported before schedules existed takes [B, D]),
clock [T, 3] float32 (each frame's time encoding as (t, t_next, w); a file exported before the clock
takes length [1] int64), and the GRU state: state [L, B, H], state_z [B, D] and pull [1], the GRUs
starting from (1 - pull) state + pull start_state(state_z) (a clip: zeros, its first frame's z' and 1;
umcvae.state_refresh passes its pieces' own; a file exported before the state refresh has none)."""
import numpy as np


def takes_schedules(session) -> bool:
    """Whether the session's gamma input is a per-frame schedule [B, T, D]."""
    return len(next(i for i in session.get_inputs() if i.name == "gamma").shape) == 3


def takes_clock(session) -> bool:
    """Whether the session takes each frame's clock [T, 3] rather than length [1]."""
    return any(i.name == "clock" for i in session.get_inputs())


def modulate(z: np.ndarray, gamma: np.ndarray, beta: np.ndarray) -> np.ndarray:
    """z' = gamma * z + beta (FiLM), float32."""
    return (np.asarray(gamma) * np.asarray(z) + np.asarray(beta)).astype(np.float32)


def state_input_shape(session) -> tuple[int, int] | None:
    """(layers, hidden) of the session's state input [L, B, H], or None if it takes no state."""
    spec = next((i for i in session.get_inputs() if i.name == "state"), None)
    return None if spec is None else (int(spec.shape[0]), int(spec.shape[2]))


def decoder_feeds(session, z: np.ndarray, gamma: np.ndarray, beta: np.ndarray, frames: int,
                  clock: np.ndarray | None = None, state: tuple | None = None) -> dict:
    """gamma, beta [B, D] (one clip: the same row every frame) or [B, T, D]; clock [T, 3] (default
    (t, t, 0) for t = 0..T-1, one clip); state (state [L, B, H], state_z [B, D], pull) or None (a
clip's start) -> the feed dict."""
    gamma, beta = np.asarray(gamma, np.float32), np.asarray(beta, np.float32)
    if takes_schedules(session) and gamma.ndim == 2:
        gamma, beta = (np.ascontiguousarray(np.broadcast_to(x[:, None, :], (len(x), frames, x.shape[1])))
                       for x in (gamma, beta))
    elif gamma.ndim == 3 and not takes_schedules(session):
        raise ValueError("this decoder.onnx takes one (gamma, beta) row per sample, not a per-frame schedule: "
                         "re-export it with python -m umcvae.export")
    feeds = {"z": np.asarray(z, np.float32), "gamma": gamma, "beta": beta}
    if takes_clock(session):
        if clock is None:
            t = np.arange(frames, dtype=np.float32)
            clock = np.stack((t, t, np.zeros_like(t)), axis=1)
        feeds["clock"] = np.ascontiguousarray(clock, np.float32)
        if feeds["clock"].shape != (frames, 3):
            raise ValueError(f"clock must have one (t, t_next, w) row per frame ({frames}, 3), got shape {feeds['clock'].shape}")
    elif clock is not None:
        raise ValueError("this decoder.onnx takes no clock (it was exported before sequences had one): "
                         "re-export it with python -m umcvae.export")
    else:
        feeds["length"] = np.array([frames], dtype=np.int64)
    shape = state_input_shape(session)
    if shape is not None:
        if state is None:
            first = (lambda x: x[:, 0]) if feeds["gamma"].ndim == 3 else (lambda x: x)  # noqa: E731
            z0 = modulate(feeds["z"], first(feeds["gamma"]), first(feeds["beta"]))
            state = (np.zeros((shape[0], len(z), shape[1]), np.float32), z0, 1.0)
        feeds["state"] = np.ascontiguousarray(state[0], np.float32)
        feeds["state_z"] = np.ascontiguousarray(state[1], np.float32)
        feeds["pull"] = np.array([state[2]], np.float32)
    elif state is not None:
        raise ValueError("this decoder.onnx takes no GRU state (it was exported before the state refresh): "
                         "re-export it with python -m umcvae.export")
    return feeds
