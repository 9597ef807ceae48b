"""umcvae.model.temporal_decoder: any length, latent reinforcement, FiLM identity, ONNX export, FiLM schedules."""
import numpy as np
import pytest
import torch

from umcvae.model import ModelConfig, TemporalDecoder, film, length_tensor

torch.set_num_threads(1)
D = 256


@pytest.mark.parametrize("frames", [16, 40, 64, 120, 200])
def test_decoder_generates_any_length(model, frames):
    gamma, beta = model.modulation(torch.randn(2, 64, 147), torch.tensor([1, 2]))
    motion = model.generate(gamma, beta, frames, generator=torch.Generator().manual_seed(0))
    assert motion.shape == (2, frames, 147)
    assert torch.isfinite(motion).all()


def gru_inputs(decoder: TemporalDecoder, z, gamma, beta, frames=32):
    seen = []
    hooks = [g.register_forward_hook(lambda m, a, o: seen.append(a[0].detach().clone())) for g in decoder.grus]
    with torch.no_grad():
        decoder(z, gamma, beta, length_tensor(frames))
    for h in hooks:
        h.remove()
    return seen


@pytest.mark.parametrize("reinforce", [True, False])
def test_latent_reinforcement_feeds_z_into_gru_layers_2_to_4(reinforce):
    torch.manual_seed(0)
    dec = TemporalDecoder(ModelConfig(latent_reinforcement=reinforce)).eval()
    z = torch.randn(2, D)
    # gamma = 0 cuts z out of z' = gamma * z + beta, so z can reach the GRUs only through LR
    gamma, beta = torch.zeros(2, D), torch.randn(2, D)
    a = gru_inputs(dec, z, gamma, beta)
    b = gru_inputs(dec, z + torch.randn(2, D), gamma, beta)
    assert len(a) == 4
    assert torch.equal(a[0], b[0])  # layer 1 sees z' only
    for layer in (1, 2, 3):
        changed = not torch.allclose(a[layer], b[layer])
        assert changed == reinforce, f"GRU layer {layer + 1}"


def test_gamma_one_beta_zero_is_the_unmodulated_path():
    torch.manual_seed(0)
    dec = TemporalDecoder(ModelConfig()).eval()
    z = torch.randn(3, D)
    with torch.no_grad():
        modulated = dec(z, torch.ones(3, D), torch.zeros(3, D), length_tensor(50))
        plain = dec.decode_modulated(z, z, length_tensor(50))
    assert torch.equal(modulated, plain)
    assert torch.equal(film(z, torch.ones(3, D), torch.zeros(3, D)), z)


def test_decoder_exports_to_onnx_with_dynamic_length(tmp_path):
    ort = pytest.importorskip("onnxruntime")
    torch.manual_seed(0)
    dec = TemporalDecoder(ModelConfig()).eval()
    path = str(tmp_path / "decoder.onnx")
    args = (torch.zeros(1, D), torch.ones(1, D), torch.zeros(1, D), length_tensor(60))
    torch.onnx.export(dec, args, path, dynamo=False, opset_version=17,
                      input_names=["z", "gamma", "beta", "length"], output_names=["motion"],
                      dynamic_axes={"z": {0: "B"}, "gamma": {0: "B"}, "beta": {0: "B"}, "motion": {0: "B", 1: "T"}})
    sess = ort.InferenceSession(path, providers=["CPUExecutionProvider"])
    g = torch.Generator().manual_seed(1)
    for frames, batch in ((40, 1), (120, 3)):
        z, gamma, beta = (torch.randn(batch, D, generator=g) for _ in range(3))
        with torch.no_grad():
            ref = dec(z, gamma, beta, length_tensor(frames)).numpy()
        out = sess.run(None, {"z": z.numpy(), "gamma": gamma.numpy(), "beta": beta.numpy(),
                              "length": length_tensor(frames).numpy()})[0]
        assert out.shape == (batch, frames, 147)
        assert abs(out - ref).max() < 1e-4


class Input:
    """An onnxruntime session input's name and shape (for decoder_feeds)."""

    def __init__(self, name, shape):
        self.name, self.shape = name, shape


class Session:
    """The inputs of a decoder graph: z, gamma, beta of the given rank, then a length or a clock."""

    def __init__(self, rank=3, last=None):
        self.rank, self.last = rank, last or Input("length", [1])

    def get_inputs(self):
        film = ["B", "T", D] if self.rank == 3 else ["B", D]
        return [Input("z", ["B", D]), Input("gamma", film), Input("beta", film), self.last]


def test_onnx_feeds_repeat_one_row_per_sample_for_a_schedule_graph():
    from umcvae.onnx_feeds import decoder_feeds
    g = torch.randn(2, D).numpy()
    feeds = decoder_feeds(Session(3), g, g, g, 7)
    assert feeds["gamma"].shape == (2, 7, D) and (feeds["gamma"][:, 6] == g).all()
    assert decoder_feeds(Session(2), g, g, g, 7)["gamma"].shape == (2, D)
    with pytest.raises(ValueError, match="re-export"):
        decoder_feeds(Session(2), g, feeds["gamma"], feeds["beta"], 7)


def test_the_default_clock_is_the_length_path_and_a_restarted_clock_changes_only_what_follows():
    torch.manual_seed(0)
    dec = TemporalDecoder(ModelConfig(decoder_input="mlp", decoder_residual=True, decoder_initial_state=True)).eval()
    z, gamma, beta = torch.randn(2, D), 1 + 0.2 * torch.randn(2, D), 0.2 * torch.randn(2, D)
    from umcvae.decoder_clock import plain_clock
    clip_clock = lambda n: torch.from_numpy(plain_clock(n))  # noqa: E731
    with torch.no_grad():
        plain = dec(z, gamma, beta, length_tensor(50))
        clocked = dec(z, gamma, beta, None, clip_clock(50))
        restart = clip_clock(50)
        restart[30:, :2] -= 30.0  # two segments: 30 + 20 frames, no transition
        seq = dec(z, gamma, beta, None, restart)
        blend = clip_clock(50)
        blend[:, 1], blend[:, 2] = 7.0, 1.0  # all weight on t_next: every frame at t = 7
        at7 = dec(z, gamma, beta, None, blend)
    assert torch.equal(plain, clocked)
    assert torch.equal(seq[:, :30], plain[:, :30])  # the decoder is causal: the past is untouched
    assert (seq[:, 30:] - plain[:, 30:]).abs().max() > 1e-3
    te = dec.time_encoding(None, blend)
    assert torch.allclose(te, dec.encode_time(torch.full((50,), 7.0)), atol=1e-6)
    assert not torch.equal(at7, plain)


def test_onnx_feeds_give_the_clock_to_a_clocked_graph_and_length_to_an_older_one():
    from umcvae.onnx_feeds import decoder_feeds
    g = torch.randn(1, D).numpy()
    clocked = Session(last=Input("clock", ["T", 3]))
    assert decoder_feeds(clocked, g, g, g, 3)["clock"].tolist() == [[0, 0, 0], [1, 1, 0], [2, 2, 0]]
    seq = np.array([[0, 0, 0], [1, 0, 0.5], [1, 1, 1], [0, 0, 0], [1, 1, 0]], np.float32)
    assert (decoder_feeds(clocked, g, g, g, 5, seq)["clock"] == seq).all()
    with pytest.raises(ValueError, match="one .t, t_next, w. row per frame"):
        decoder_feeds(clocked, g, g, g, 6, seq)
    older = Session()
    assert decoder_feeds(older, g, g, g, 5)["length"].tolist() == [5]
    with pytest.raises(ValueError, match="takes no clock"):
        decoder_feeds(older, g, g, g, 5, seq)
