"""umcvae.sample's sequence filmstrip: the segment grammar and one pass over the whole sequence."""
import os

import numpy as np
import pytest
import torch

from umcvae.model import ModelConfig, UMCVAE
from umcvae.sample import parse_segments, render_sequence

BODY = os.path.join(os.path.dirname(__file__), "..", "..", "public", "models", "body.glb")
torch.set_num_threads(1)


def test_segments_parse_and_bad_ones_are_named():
    names = ["walk", "run"]
    assert parse_segments("walk:60,run:40", names) == [("walk", 60), ("run", 40)]
    with pytest.raises(ValueError, match="segment 2 'jog:40': unknown action 'jog'"):
        parse_segments("walk:60,jog:40", names)
    with pytest.raises(ValueError, match="segment 1 'walk:10': expected action:frames with 20-200 frames"):
        parse_segments("walk:10", names)


def test_a_sequence_is_drawn_as_the_page_decodes_it(tmp_path, monkeypatch):
    """One motion, decoded in one pass: a FiLM row per frame, on one clock."""
    torch.manual_seed(0)
    model = UMCVAE(ModelConfig(num_actions=2, aawe_node_channels=(6, 8, 6), gagcn_gating_hidden=16,
                               aawe_temporal_channels=32)).eval()
    rng = np.random.default_rng(0)
    bank = {"film": rng.standard_normal((4, 512)).astype(np.float32), "action": np.array([0, 0, 1, 1]),
            "action_names": np.array(["walk", "run"])}
    pieces = []
    decode = model.decoder.decode_from_state
    monkeypatch.setattr(model.decoder, "decode_from_state", lambda zm, *rest: pieces.append(tuple(zm.shape))
                        or decode(zm, *rest))
    out = tmp_path / "seq.png"
    render_sequence(model, bank, "walk:30,run:20", 2, 8, 0, str(out), BODY)
    assert pieces == [(2, 50, 256)]  # one pass over the 50 frames, a row per frame
    assert out.stat().st_size > 1000
