"""Real data for evaluation, from a prepared dataset file (docs/architecture.md)."""
import numpy as np

from umcvae.evaluate.protocol import RealData


def load_real(path: str) -> tuple[RealData, list]:
    from umcvae.data.dataset import load_dataset
    ds = load_dataset(path)
    split = np.asarray(ds.split)
    real = RealData(frames=np.asarray(ds.frames, dtype=np.float32), clip_start=np.asarray(ds.clip_start),
                    clip_length=np.asarray(ds.clip_length), action=np.asarray(ds.action),
                    train=np.flatnonzero(split == 0), test=np.flatnonzero(split == 1),
                    names=tuple(str(a) for a in ds.action_names))
    return real, list(real.names)
