"""umcvae.model: shapes, the instance norm's place, latent reinforcement, FiLM identity, config errors."""
import pytest
import torch

from umcvae.model import (ActionAgnosticEncoder, ModelConfig, TemporalDecoder, UMCVAE, film,
                          length_tensor)

torch.set_num_threads(1)
D = 256


@pytest.fixture(scope="module")
def model():
    torch.manual_seed(0)
    return UMCVAE(ModelConfig(num_actions=5)).eval()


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


@pytest.mark.parametrize("frames", [16, 40, 64, 120, 200])
def test_decoder_generates_any_length(model, frames):
    gamma, beta = model.modulation(torch.randn(2, 64, 147), torch.tensor([1, 2]))
    motion = model.generate(gamma, beta, frames, generator=torch.Generator().manual_seed(0))
    assert motion.shape == (2, frames, 147)
    assert torch.isfinite(motion).all()


def test_instance_norm_sits_between_layers_3_and_4():
    enc = ActionAgnosticEncoder(ModelConfig())
    order = []
    for i, conv in enumerate(enc.convs):
        conv.register_forward_hook(lambda m, a, o, i=i: order.append(f"conv{i + 1}"))
    enc.instance_norm.register_forward_hook(lambda m, a, o: order.append("in"))
    seen = {}
    enc.instance_norm.register_forward_hook(lambda m, a, o: seen.update(x=a[0], y=o))
    enc(torch.randn(2, 64, 147))
    assert order == ["conv1", "conv2", "conv3", "in", "conv4", "conv5", "conv6"]
    assert isinstance(enc.instance_norm, torch.nn.InstanceNorm1d)
    # the IN input is layer 3's output (8 frames for a 64-frame window), normalised over time
    assert seen["x"].shape[-1] == 8
    assert torch.allclose(seen["y"].mean(-1), torch.zeros(()), atol=1e-5)


def test_ablations_remove_instance_norm():
    assert isinstance(ActionAgnosticEncoder(ModelConfig(instance_norm=False)).instance_norm, torch.nn.Identity)
    m = UMCVAE(ModelConfig(modulation="bias"))
    assert isinstance(m.action_agnostic_encoder.instance_norm, torch.nn.Identity)
    assert not hasattr(m, "action_aware_encoder")
    gamma, beta = m.modulation(None, torch.tensor([0, 1]))
    assert torch.equal(gamma, torch.ones(2, D))
    # the label reaches the encoder in the bias ablation
    x = torch.randn(1, 64, 147)
    mu0, _ = m.encode(x, torch.tensor([0]))
    mu1, _ = m.encode(x, torch.tensor([1]))
    assert not torch.allclose(mu0, mu1)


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


def test_film_generator_starts_near_identity(model):
    gamma, beta = model.modulation(torch.randn(4, 64, 147), torch.tensor([0, 1, 2, 3]))
    assert (gamma - 1).abs().mean() < 0.5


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


def test_config_rejects_unknown_keys_and_bad_values():
    with pytest.raises(ValueError, match="unknown model config key"):
        ModelConfig.from_dict({"latent_dims": 128})
    with pytest.raises(ValueError, match="modulation"):
        ModelConfig(modulation="concat")
    with pytest.raises(ValueError, match="6 temporal conv"):
        ModelConfig(aage_kernels=(15, 15, 7))
    with pytest.raises(ValueError, match="decoder_hidden"):
        ModelConfig(decoder_hidden=128)
    cfg = ModelConfig.from_dict(ModelConfig(latent_dim=256).to_dict())
    assert cfg == ModelConfig()


def test_a_retired_option_is_read_at_its_no_op_value_and_refused_otherwise():
    from umcvae.model import model_config_of
    cfg = ModelConfig().to_dict()
    assert model_config_of({"config": {"model": {**cfg, "latent_time_modulation": False}}}) == ModelConfig()
    with pytest.raises(ValueError, match="latent_time_modulation"):
        model_config_of({"config": {"model": {**cfg, "latent_time_modulation": True}}})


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


def test_all_steps_readout_sees_the_end_of_the_window():
    """first_step (the paper's) reads step 0 of the 4th conv, whose receptive field ends at frame 57:
    a change in the last frames reaches mu only through the instance norm's statistics (off here);
    all_steps reads every step."""
    torch.manual_seed(0)
    x = torch.randn(2, 64, 147)
    y = x.clone()
    y[:, 60:] += 1.0
    for readout, reaches in (("first_step", False), ("all_steps", True)):
        enc = UMCVAE(ModelConfig(aage_readout=readout, instance_norm=False)).eval()
        with torch.no_grad():
            moved = (enc.encode(x, torch.tensor([0, 1]))[0] - enc.encode(y, torch.tensor([0, 1]))[0]).abs().max()
        assert (moved > 1e-6) == reaches, readout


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


def test_onnx_feeds_repeat_one_row_per_sample_for_a_schedule_graph():
    from umcvae.onnx_feeds import decoder_feeds

    class Input:
        def __init__(self, name, shape):
            self.name, self.shape = name, shape

    class Session:
        def __init__(self, rank):
            self.rank = rank

        def get_inputs(self):
            return [Input("z", ["B", D]), Input("gamma", ["B", "T", D][-self.rank:] if self.rank == 3 else ["B", D])]

    g = torch.randn(2, D).numpy()
    feeds = decoder_feeds(Session(3), g, g, g, 7)
    assert feeds["gamma"].shape == (2, 7, D) and (feeds["gamma"][:, 6] == g).all()
    assert decoder_feeds(Session(2), g, g, g, 7)["gamma"].shape == (2, D)
    with pytest.raises(ValueError, match="re-export"):
        decoder_feeds(Session(2), g, feeds["gamma"], feeds["beta"], 7)
