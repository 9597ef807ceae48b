"""umcvae.state_refresh: the plan of pieces, the pulls, and decoding in pieces against one pass."""
import numpy as np
import pytest
import torch

from umcvae.evaluate.sequence_ops import schedule, segment_clock
from umcvae.model import ModelConfig, TemporalDecoder, length_tensor
from umcvae.state_refresh import StatefulDecoder, per_frame_pull, refresh_plan, refreshed_pass, torch_step

torch.set_num_threads(1)
CFG = dict(latent_dim=32, decoder_hidden=32, decoder_gru_layers=2, decoder_residual=True, decoder_initial_state=True,
           decoder_input="mlp")


@pytest.fixture(scope="module")
def decoder():
    torch.manual_seed(0)
    return TemporalDecoder(ModelConfig(**CFG)).eval()


def sequence(d: int, frames, seed=0, batch=2):
    rng = np.random.default_rng(seed)
    z = rng.standard_normal((batch, d)).astype(np.float32)
    rows = np.concatenate((1 + 0.3 * rng.standard_normal((batch, len(frames), d)),
                           0.5 * rng.standard_normal((batch, len(frames), d))), axis=2).astype(np.float32)
    return z, rows


def test_per_frame_pull_leaves_the_rest_of_the_state_after_the_transition():
    f = per_frame_pull(12, 0.5)
    assert (1 - f) ** 12 == pytest.approx(0.5)
    assert per_frame_pull(12, 0.0) == 0.0 and per_frame_pull(0, 0.5) == 0.0 and per_frame_pull(5, 1.0) == 1.0
    with pytest.raises(ValueError, match=r"\[0, 1\]"):
        per_frame_pull(12, 1.5)


def test_the_plan_covers_every_frame_once_and_steps_the_transitions_one_by_one():
    frames = [60, 60, 40]
    plan = refresh_plan(frames, 12, 0.5)
    assert plan[0] == (0, 54, 0, 1.0)  # a clip's start, up to the first transition (centred on frame 60)
    covered = [t for a, b, _, _ in plan for t in range(a, b)]
    assert covered == list(range(160))
    singles = [(a, target) for a, b, target, pull in plan if pull not in (0.0, 1.0)]
    assert [a for a, _ in singles] == list(range(54, 66)) + list(range(114, 126))
    assert [t for _, t in singles] == [1] * 12 + [2] * 12  # pulled toward the next segment
    assert all(b - a == 1 for a, b, _, pull in plan if 0 < pull < 1)
    assert plan[-1] == (126, 160, 2, 0.0)


def test_no_transition_or_no_refresh_is_one_piece():
    assert refresh_plan([60, 60], 0, 0.5) == [(0, 120, 0, 1.0)]
    assert refresh_plan([60, 60, 30], 12, 0.0) == [(0, 150, 0, 1.0)]


def test_pieces_without_a_refresh_give_the_one_pass(decoder):
    """Decoding in pieces, each from the state the previous left, is the same computation as one pass."""
    frames, tr = [30, 25, 20], 8
    z, rows = sequence(32, frames)
    film = np.stack([schedule(r, frames, tr, "linear") for r in rows])
    clock = segment_clock(frames, tr, "linear")
    with torch.no_grad():
        one = decoder(torch.from_numpy(z), torch.from_numpy(film[..., :32]), torch.from_numpy(film[..., 32:]),
                      length_tensor(sum(frames)), torch.from_numpy(clock)).numpy()
    # fraction 1e-9: the transitions are still stepped frame by frame, with a pull too small to matter
    pieces = refreshed_pass(torch_step(decoder), z, rows, film, clock, frames, tr, (2, 32), 1e-9)
    assert len(refresh_plan(frames, tr, 1e-9)) > 10
    assert np.abs(pieces - one).max() < 1e-5


def test_the_refresh_changes_only_what_follows_the_first_transition(decoder):
    frames, tr = [30, 30, 20], 8
    z, rows = sequence(32, frames, seed=1)
    film = np.stack([schedule(r, frames, tr, "linear") for r in rows])
    clock = segment_clock(frames, tr, "linear")
    step = torch_step(decoder)
    carried = refreshed_pass(step, z, rows, film, clock, frames, tr, (2, 32), 1e-9)
    refreshed = refreshed_pass(step, z, rows, film, clock, frames, tr, (2, 32), 0.5)
    assert np.array_equal(carried[:, :26], refreshed[:, :26])  # before the first transition (frames 26-33)
    assert np.abs(carried[:, 26:] - refreshed[:, 26:]).max() > 1e-3


def test_a_full_refresh_ends_the_transition_in_the_next_segments_start_state(decoder):
    """fraction 1: the last transition frame starts from start_state(z'_next) exactly."""
    z, rows = sequence(32, [20, 20], seed=2, batch=1)
    zn = rows[:, 1, :32] * z + rows[:, 1, 32:]
    start = decoder.start_state(torch.from_numpy(zn)).detach().numpy()
    seen = []
    step = torch_step(decoder)

    def spy(z_, g, b, c, state, state_z, pull):
        seen.append(((1 - pull) * state + pull * start, pull, state_z))
        return step(z_, g, b, c, state, state_z, pull)
    film = np.stack([schedule(r, [20, 20], 4, "linear") for r in rows])
    refreshed_pass(spy, z, rows, film, segment_clock([20, 20], 4, "linear"), [20, 20], 4, (2, 32), 1.0)
    h, pull, state_z = seen[-2]  # the transition's last frame (the piece after it has pull 0)
    assert pull == 1.0 and np.allclose(state_z, zn)
    assert np.allclose(h, start)


def test_the_graph_module_with_a_clip_start_is_the_decoder(decoder):
    z = torch.randn(3, 32)
    gamma, beta = 1 + 0.2 * torch.randn(3, 32), 0.3 * torch.randn(3, 32)
    t = torch.arange(40, dtype=torch.float32)
    clock = torch.stack((t, t, torch.zeros(40)), 1)
    with torch.no_grad():
        want = decoder(z, gamma, beta, length_tensor(40))
        got, state = StatefulDecoder(decoder)(z, gamma[:, None].expand(-1, 40, -1), beta[:, None].expand(-1, 40, -1),
                                              clock, torch.zeros(2, 3, 32), gamma * z + beta, torch.ones(1))
    assert torch.abs(got - want).max() < 1e-5
    assert state.shape == (2, 3, 32)
