"""umcvae.model.agnostic_encoder: the instance norm's place, its ablation, the all-steps readout."""
import torch

from umcvae.model import ActionAgnosticEncoder, ModelConfig, UMCVAE

torch.set_num_threads(1)
D = 256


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
