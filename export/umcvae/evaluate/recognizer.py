"""Action recognition model of Action2Motion, the feature extractor of every metric.

A GRU over joint positions (24 x 3 = 72 inputs), hidden 128, 2 layers; the hidden state at the
last valid frame goes through Linear(128, 30) -> tanh -> Linear(30, classes). The 30-d tanh
output is the feature vector of FID, diversity and multimodality. The initial hidden state is
zero (Action2Motion drew it at random), so features are deterministic.

Retrain: `python -m umcvae.evaluate.recognizer --data data/bandai10.npz --out export/checkpoints/recognizer_bandai10.pt`
"""
from dataclasses import asdict, dataclass

import numpy as np
import torch
from torch import nn


@dataclass
class RecognizerConfig:
    num_classes: int
    input_dim: int = 72
    hidden: int = 128
    layers: int = 2
    feature_dim: int = 30


class ActionRecognizer(nn.Module):
    def __init__(self, config: RecognizerConfig):
        super().__init__()
        self.config = config
        self.gru = nn.GRU(config.input_dim, config.hidden, config.layers, batch_first=True)
        self.to_feature = nn.Linear(config.hidden, config.feature_dim)
        self.classifier = nn.Linear(config.feature_dim, config.num_classes)

    def forward(self, joints: torch.Tensor, lengths: torch.Tensor | None = None):
        """joints [B, T, 24, 3] or [B, T, 72] (metres); lengths [B] valid frames (default T).

        Returns (logits [B, classes], features [B, 30]).
        """
        x = joints.reshape(joints.shape[0], joints.shape[1], -1)
        b, t, _ = x.shape
        h0 = x.new_zeros(self.config.layers, b, self.config.hidden)
        out, _ = self.gru(x, h0)
        if lengths is None:
            last = out[:, -1]
        else:
            idx = (lengths.long().clamp(1, t) - 1).view(b, 1, 1).expand(b, 1, out.shape[-1])
            last = out.gather(1, idx).squeeze(1)
        features = torch.tanh(self.to_feature(last))
        return self.classifier(features), features


def save_recognizer(model: ActionRecognizer, path: str, extra: dict) -> None:
    """Weights + config + provenance, written atomically."""
    from umcvae.io_utils import atomic_torch_save
    atomic_torch_save({"config": asdict(model.config), "model": model.state_dict(), **extra}, path)


def load_recognizer(path: str) -> tuple[ActionRecognizer, dict]:
    """Weights only; CheckpointError naming the file when it is damaged or not a recognizer's."""
    from umcvae.errors import first_line
    from umcvae.io_utils import CheckpointError, load_checkpoint
    blob = load_checkpoint(path, "an action recognizer checkpoint")
    try:
        model = ActionRecognizer(RecognizerConfig(**blob["config"]))
        model.load_state_dict(blob["model"])
    except (TypeError, ValueError, RuntimeError) as e:
        raise CheckpointError(path, f"is not an action recognizer checkpoint ({type(e).__name__}: {first_line(e)})") from e
    model.eval()
    return model, blob


@torch.no_grad()
def extract(model: ActionRecognizer, joints: np.ndarray, batch: int = 256) -> tuple[np.ndarray, np.ndarray]:
    """joints [N, T, 24, 3] -> (logits [N, classes], features [N, 30]) as float64 numpy."""
    logits, feats = [], []
    for i in range(0, len(joints), batch):
        lg, ft = model(torch.as_tensor(joints[i:i + batch], dtype=torch.float32))
        logits.append(lg.double().numpy())
        feats.append(ft.double().numpy())
    return np.concatenate(logits), np.concatenate(feats)
