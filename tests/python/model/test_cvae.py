"""umcvae.model.cvae: the training pass, prior-z windows, the FiLM generator's start, the dynamics switches (training, ONNX export, FiLM schedules)."""
import pytest
import torch

from umcvae.model import ModelConfig, TemporalDecoder, UMCVAE, length_tensor

torch.set_num_threads(1)
D = 256


def test_training_forward_shapes(model):
    x = torch.randn(3, 64, 147)
    out = model.train()(x, torch.tensor([0, 3, 4]))
    model.eval()
    assert out["recon"].shape == (3, 64, 147)
    for key in ("mu", "logvar", "z", "gamma", "beta"):
        assert out[key].shape == (3, D)


def test_prior_z_windows_decode_from_noise_not_from_the_encoder(model):
    """prior_z_rate = 1: the reconstruction no longer depends on the action-agnostic encoder, so
    only the KL term reaches it; rate 0 keeps the encoder's z."""
    x = torch.randn(4, 64, 147)
    a = torch.tensor([0, 1, 2, 3])
    model.train()
    torch.manual_seed(1)
    out = model(x, a, prior_z_rate=1.0)
    model.zero_grad()
    out["recon"].pow(2).mean().backward()
    encoder_grads = [p.grad for p in model.action_agnostic_encoder.parameters()]
    assert all(g is None or g.abs().max() == 0 for g in encoder_grads)
    film_grads = [p.grad for p in model.film_generator.parameters()]
    assert all(g is not None and g.abs().max() > 0 for g in film_grads)
    torch.manual_seed(1)
    kept = model(x, a, prior_z_rate=0.0)
    eps = (kept["z"] - kept["mu"]) / torch.exp(0.5 * kept["logvar"])
    assert torch.allclose(eps.std(), torch.tensor(1.0), atol=0.2)  # the reparameterised encoder z
    assert not torch.allclose(out["z"], kept["z"])
    model.zero_grad()
    model.eval()


def test_prior_frames_decode_the_prior_rows_past_the_window_from_frame_0(model):
    """train.prior_decode_frames: the encoders read the window, the prior-z rows are decoded for all
    the frames from clock 0, and a row's first window is the same as a plain decode's."""
    x, a = torch.randn(6, 128, 147), torch.zeros(6, dtype=torch.long)
    model.train()
    torch.manual_seed(3)
    out = model(x, a, prior_z_rate=0.5, prior_frames=128)
    torch.manual_seed(3)
    plain = model(x[:, :64], a, prior_z_rate=0.5)
    model.eval()
    prior = out["from_prior"]
    assert torch.equal(prior, plain["from_prior"]) and 0 < int(prior.sum()) < 6
    assert out["recon"].shape == (6, 64, 147) and out["prior_recon"].shape == (int(prior.sum()), 128, 147)
    torch.testing.assert_close(out["recon"], plain["recon"], atol=1e-5, rtol=1e-4)
    torch.testing.assert_close(out["prior_recon"][:, :64], plain["recon"][prior], atol=1e-5, rtol=1e-4)
    with torch.no_grad():
        alone = model.decoder(out["z"][prior], out["gamma"][prior], out["beta"][prior], length_tensor(128))
    torch.testing.assert_close(out["prior_recon"], alone, atol=1e-5, rtol=1e-4)


def test_next_frames_decode_the_other_rows_past_their_window(model):
    """train.continuation_l2: the encoder-z rows are decoded next_frames past the window, on the same
    clock and state as the window's frames ("recon" unchanged, "recon_next" the frames after)."""
    x, a = torch.randn(6, 128, 147), torch.zeros(6, dtype=torch.long)
    model.train()
    torch.manual_seed(3)
    out = model(x, a, prior_z_rate=0.5, prior_frames=128, next_frames=16)
    torch.manual_seed(3)
    plain = model(x, a, prior_z_rate=0.5, prior_frames=128)
    model.eval()
    own = ~out["from_prior"]
    assert out["recon_next"].shape == (6, 16, 147) and plain["recon_next"] is None
    torch.testing.assert_close(out["recon"], plain["recon"], atol=1e-5, rtol=1e-4)
    with torch.no_grad():
        alone = model.decoder(out["z"][own], out["gamma"][own], out["beta"][own], length_tensor(80))
    torch.testing.assert_close(out["recon_next"][own], alone[:, 64:], atol=1e-5, rtol=1e-4)


def test_prior_z_rate_picks_about_that_fraction_of_windows(model):
    x, a = torch.randn(200, 64, 147), torch.zeros(200, dtype=torch.long)
    model.train()
    with torch.no_grad():
        mu, logvar = model.encode(x, a)
        torch.manual_seed(3)
        out = model(x, a, prior_z_rate=0.3)
        torch.manual_seed(3)  # the same draws: reparameterisation noise first, then the choice
        encoder_z = mu + torch.randn_like(mu) * torch.exp(0.5 * logvar)
    model.eval()
    kept = torch.isclose(out["z"], encoder_z, atol=1e-6).all(dim=1)
    assert 0.2 < 1 - kept.float().mean().item() < 0.4


def test_film_generator_starts_near_identity(model):
    gamma, beta = model.modulation(torch.randn(4, 64, 147), torch.tensor([0, 1, 2, 3]))
    assert (gamma - 1).abs().mean() < 0.5


DYNAMICS_SWITCHES = {"aage_readout": "all_steps", "aage_window_skip": True, "decoder_input": "mlp",
                     "decoder_residual": True, "decoder_initial_state": True, "decoder_gru_layers": 2}


def test_the_papers_configuration_keeps_its_weights_when_the_switches_are_off():
    """Checkpoints trained before the switches existed load strictly into the default config."""
    keys = set(UMCVAE(ModelConfig()).state_dict())
    assert not any(k.startswith(("decoder.input_mlp", "decoder.norms", "decoder.initial_state",
                                 "action_agnostic_encoder.window_skip")) for k in keys)
    assert UMCVAE(ModelConfig()).action_agnostic_encoder.to_mu.in_features == 256


@pytest.mark.parametrize("switch", sorted(DYNAMICS_SWITCHES))
def test_each_dynamics_switch_trains_and_decodes_any_length(switch):
    torch.manual_seed(0)
    m = UMCVAE(ModelConfig(**{switch: DYNAMICS_SWITCHES[switch]}))
    x, a = torch.randn(3, 64, 147), torch.tensor([0, 1, 2])
    out = m(x, a, prior_z_rate=0.5)
    (out["recon"] - x).pow(2).mean().backward()
    assert out["recon"].shape == (3, 64, 147)
    assert all(p.grad is not None for n, p in m.named_parameters() if switch.split("_")[0] in n and p.requires_grad)
    m.eval()
    with torch.no_grad():
        assert m.generate(torch.ones(2, D), torch.zeros(2, D), 150).shape == (2, 150, 147)
        if switch.startswith("aage"):  # other window lengths are pooled to the 64-frame readout
            assert m.encode(torch.randn(2, 48, 147), a[:2])[0].shape == (2, D)


@pytest.mark.parametrize("switches", [{}, {k: v for k, v in DYNAMICS_SWITCHES.items() if not k.startswith("aage")}])
def test_a_constant_film_schedule_is_the_one_row_path_and_a_changing_one_changes_the_motion(switches):
    from umcvae.model import constant_schedule
    torch.manual_seed(0)
    dec = TemporalDecoder(ModelConfig(**switches)).eval()
    z, gamma, beta = torch.randn(2, D), 1 + 0.3 * torch.randn(2, D), 0.3 * torch.randn(2, D)
    with torch.no_grad():
        one_row = dec(z, gamma, beta, length_tensor(50))
        schedule = dec(z, constant_schedule(gamma, 50), constant_schedule(beta, 50), length_tensor(50))
        switched = constant_schedule(beta, 50)
        switched[:, 30:] += 0.5  # another action's beta from frame 30 on
        changed = dec(z, constant_schedule(gamma, 50), switched, length_tensor(50))
    assert (one_row - schedule).abs().max() < 1e-5
    assert (changed[:, :30] - one_row[:, :30]).abs().max() < 1e-6  # the recurrence looks only backwards
    assert (changed[:, 30:] - one_row[:, 30:]).abs().max() > 1e-3


def test_initial_state_and_residual_decoder_export_to_onnx(tmp_path):
    ort = pytest.importorskip("onnxruntime")
    torch.manual_seed(0)
    dec = TemporalDecoder(ModelConfig(**{k: v for k, v in DYNAMICS_SWITCHES.items()
                                         if not k.startswith("aage")})).eval()
    path = str(tmp_path / "decoder.onnx")
    torch.onnx.export(dec, (torch.zeros(1, D), torch.ones(1, D), torch.zeros(1, D), length_tensor(60)), path,
                      dynamo=False, opset_version=17, input_names=["z", "gamma", "beta", "length"],
                      output_names=["motion"],
                      dynamic_axes={"z": {0: "B"}, "gamma": {0: "B"}, "beta": {0: "B"}, "motion": {0: "B", 1: "T"}})
    sess = ort.InferenceSession(path, providers=["CPUExecutionProvider"])
    z, gamma, beta = torch.randn(3, D), 1 + 0.2 * torch.randn(3, D), 0.2 * torch.randn(3, D)
    with torch.no_grad():
        ref = dec(z, gamma, beta, length_tensor(90)).numpy()
    out = sess.run(None, {"z": z.numpy(), "gamma": gamma.numpy(), "beta": beta.numpy(),
                          "length": length_tensor(90).numpy()})[0]
    assert abs(out - ref).max() < 1e-4


def test_logvar_max_bounds_the_posterior_softly_and_none_is_the_papers_encoder():
    torch.manual_seed(0)
    free = UMCVAE(ModelConfig(num_actions=3))
    bounded = UMCVAE(ModelConfig(num_actions=3, logvar_max=0.0))
    bounded.load_state_dict(free.state_dict())  # the bound has no weights of its own
    with torch.no_grad():
        free.action_agnostic_encoder.to_logvar.bias.fill_(8.0)  # posteriors far wider than the prior
        bounded.action_agnostic_encoder.to_logvar.bias.fill_(8.0)
    x, a = torch.randn(2, 64, 147), torch.tensor([0, 2])
    _, wide = free.encode(x, a)
    mu, lv = bounded.encode(x, a)
    assert wide.min() > 4.0 and lv.max() < 0.0  # held under the bound
    lv.sum().backward()
    assert bounded.action_agnostic_encoder.to_logvar.bias.grad.abs().min() > 0  # soft: gradient survives
    with pytest.raises(ValueError, match="logvar_max"):
        ModelConfig(logvar_max=float("inf"))
