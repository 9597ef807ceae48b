"""umcvae.model.temporal_decoder: any length, latent reinforcement, FiLM identity, ONNX export, FiLM schedules."""
import math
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


def test_onnx_feeds_repeat_one_row_per_sample_over_the_frames():
    from umcvae.onnx_feeds import decoder_feeds
    g = torch.randn(2, D).numpy()
    feeds = decoder_feeds(g, g, g, 7)
    assert set(feeds) == {"z", "gamma", "beta"}
    assert feeds["gamma"].shape == (2, 7, D) and (feeds["gamma"][:, 6] == g).all()
    assert decoder_feeds(g, feeds["gamma"], feeds["beta"], 7)["beta"].shape == (2, 7, D)
    with pytest.raises(ValueError, match="schedules"):
        decoder_feeds(g, feeds["gamma"], feeds["beta"], 8)


def test_a_schedule_without_length_decodes_its_frames_on_one_clock_as_the_clip_path_does():
    torch.manual_seed(0)
    dec = TemporalDecoder(ModelConfig(decoder_input="mlp", decoder_residual=True, decoder_initial_state=True)).eval()
    z, gamma, beta = torch.randn(2, D), 1 + 0.2 * torch.randn(2, D), 0.2 * torch.randn(2, D)
    with torch.no_grad():
        clip = dec(z, gamma, beta, length_tensor(50))
        scheduled = dec(z, gamma[:, None].expand(2, 50, D), beta[:, None].expand(2, 50, D), None)
        changed = beta[:, None].expand(2, 50, D).clone()
        changed[:, 30:] += 0.5  # the schedule moves to another row at frame 30
        moved = dec(z, gamma[:, None].expand(2, 50, D), changed, None)
    assert torch.allclose(clip, scheduled, atol=1e-5)
    assert torch.allclose(moved[:, :30], clip[:, :30], atol=1e-5)  # causal: the past is untouched
    assert (moved[:, 30:] - clip[:, 30:]).abs().max() > 1e-3


def test_velocity_root_sums_its_steps_and_starts_still():
    torch.manual_seed(0)
    cfg = ModelConfig(decoder_input="mlp", decoder_residual=True, decoder_initial_state=True, decoder_root="velocity")
    dec = TemporalDecoder(cfg).eval()
    z, gamma, beta = torch.randn(2, D), 1 + 0.2 * torch.randn(2, D), 0.2 * torch.randn(2, D)
    with torch.no_grad():
        assert dec(z, gamma, beta, length_tensor(40))[..., [144, 146]].abs().max() == 0  # zero-initialised steps
        dec.to_pose.bias[144] = 0.05  # a constant step of 5 cm along X
        out = dec(z, gamma, beta, length_tensor(40))
    assert torch.allclose(out[0, :, 144], 0.05 * torch.arange(1, 41, dtype=torch.float32), atol=1e-5)
    with pytest.raises(ValueError, match="decoder_root"):
        ModelConfig(decoder_root="speed")


def test_heading_root_turns_the_root_and_its_steps_by_the_summed_turn():
    """decoder_root "heading": zero-initialised it is the velocity root; a turn of r rad a frame
    (bounded: MAX_TURN tanh(x / MAX_TURN)) turns the root's rotation by r (t + 1) and each step by
    the same, its length unchanged."""
    from umcvae.body.rotation import rot6d_to_matrix
    from umcvae.model.temporal_decoder import MAX_TURN
    torch.manual_seed(0)
    kw = dict(decoder_input="mlp", decoder_residual=True, decoder_initial_state=True)
    plain = TemporalDecoder(ModelConfig(decoder_root="velocity", **kw)).eval()
    dec = TemporalDecoder(ModelConfig(decoder_root="heading", **kw)).eval()
    missing, unexpected = dec.load_state_dict(plain.state_dict(), strict=False)
    assert sorted(missing) == ["to_turn.bias", "to_turn.weight"] and not unexpected
    z, gamma, beta = torch.randn(2, D), 1 + 0.2 * torch.randn(2, D), 0.2 * torch.randn(2, D)
    with torch.no_grad():
        for d in (plain, dec):
            d.to_pose.bias[144] = 0.05  # a step of 5 cm along X every frame
        assert torch.allclose(dec(z, gamma, beta, length_tensor(20)), plain(z, gamma, beta, length_tensor(20)), atol=1e-6)
        dec.to_turn.bias.fill_(0.05)
        a, b = plain(z, gamma, beta, length_tensor(20)), dec(z, gamma, beta, length_tensor(20))
    yaw = lambda p: torch.atan2(*rot6d_to_matrix(p[..., 0:6])[..., [0, 2], 2].unbind(-1))  # noqa: E731
    wrap = lambda x: torch.remainder(x + torch.pi, 2 * torch.pi) - torch.pi  # noqa: E731
    rate = MAX_TURN * math.tanh(0.05 / MAX_TURN)
    want = rate * torch.arange(1, 21, dtype=torch.float32).expand(2, 20)
    assert torch.allclose(wrap(yaw(b) - yaw(a)), want, atol=1e-4)
    step = lambda p: torch.diff(p[..., [144, 146]], dim=1, prepend=torch.zeros_like(p[:, :1, [144, 146]]))  # noqa: E731
    assert torch.allclose(step(b).norm(dim=-1), step(a).norm(dim=-1), atol=1e-5)
    assert torch.allclose(wrap(torch.atan2(*step(b).unbind(-1)) - torch.atan2(*step(a).unbind(-1))), wrap(want), atol=1e-3)
    assert torch.allclose(b[..., 6:144], a[..., 6:144]) and torch.allclose(b[..., 145], a[..., 145])


def test_heading_root_turns_at_most_max_turn_a_frame():
    from umcvae.body.rotation import rot6d_to_matrix
    from umcvae.model.temporal_decoder import MAX_TURN
    torch.manual_seed(0)
    dec = TemporalDecoder(ModelConfig(decoder_input="mlp", decoder_residual=True, decoder_initial_state=True,
                                      decoder_root="heading")).eval()
    z = torch.randn(1, D)
    yaw = lambda p: torch.atan2(*rot6d_to_matrix(p[..., 0:6])[0, :, [0, 2], 2].unbind(-1))  # noqa: E731
    with torch.no_grad():
        still = yaw(dec(z, torch.ones(1, D), torch.zeros(1, D), length_tensor(30)))
        dec.to_turn.bias.fill_(50.0)  # far past the bound
        fast = yaw(dec(z, torch.ones(1, D), torch.zeros(1, D), length_tensor(30)))
    per_frame = torch.remainder(torch.diff(fast - still) + torch.pi, 2 * torch.pi) - torch.pi
    assert torch.allclose(per_frame, torch.full_like(per_frame, MAX_TURN), atol=1e-4)


def test_a_periodic_time_encoding_repeats_every_period_and_the_paper_s_does_not():
    """model.time_encoding_period P: harmonics of P frames, TE(t + P) = TE(t); 0: the paper's sinusoid."""
    periodic = TemporalDecoder(ModelConfig(time_encoding_period=128))
    t = torch.arange(300)
    te = periodic.encode_time(t)
    assert torch.allclose(te[128:256], te[0:128], atol=1e-4) and torch.allclose(te[256:300], te[0:44], atol=1e-4)
    assert not torch.allclose(te[1], te[0], atol=1e-2)  # every frame of a period is its own
    assert math.isclose(2 * math.pi / float(periodic.inv_freq.max()), 128 / 20, rel_tol=1e-6)  # no faster than 2 pi frames
    assert math.isclose(2 * math.pi / float(periodic.inv_freq.min()), 128, rel_tol=1e-6)
    paper = TemporalDecoder(ModelConfig()).encode_time(t)
    assert not torch.allclose(paper[128:256], paper[0:128], atol=1e-2)
    for bad in (1, 3, -2, 6):  # 6: shorter than 2 pi frames, no harmonic
        with pytest.raises(ValueError, match="time_encoding_period"):
            ModelConfig(time_encoding_period=bad)
