"""umcvae.decoder_clock: the restarting clock of cyclic actions (the same cases as tests/web/generator/clock.test.ts)."""
import numpy as np
import pytest

from umcvae.decoder_clock import CLOCK, clip_clock_for, plain_clock, restart_clock
from umcvae.evaluate.sequence_ops import segment_clock


def test_a_clip_restarts_every_n_frames_with_a_crossfade_and_never_passes_n_plus_crossfade():
    c = restart_clock(plain_clock(20), 6, 2)
    assert c[:6].tolist() == [[t, t, 0] for t in range(6)]
    assert c[6].tolist() == [6, 0, 0.25] and c[7].tolist() == [7, 1, 0.75]  # the crossfade to the restarted time
    assert c[8].tolist() == [2, 2, 0]  # then the restarted time alone
    assert c[12].tolist() == [6, 0, 0.25] and c[14].tolist() == [2, 2, 0]  # every 6 frames
    assert c[:, :2].max() < 6 + 2


def test_short_clips_and_non_cyclic_actions_keep_the_plain_clock():
    assert np.array_equal(restart_clock(plain_clock(6), 6, 2), plain_clock(6))
    assert np.array_equal(clip_clock_for(200, cyclic=False), plain_clock(200))
    assert np.array_equal(clip_clock_for(200, cyclic=True, settings=None), plain_clock(200))
    c = clip_clock_for(200, cyclic=True)
    assert c[:, :2].max() < CLOCK["restart_every"] + CLOCK["crossfade"]


def test_a_sequence_restarts_only_inside_cyclic_segments_and_its_transitions_stay():
    frames, transition = [20, 20], 4
    base = segment_clock(frames, transition, "linear")
    cyclic = np.r_[np.zeros(20, bool), np.ones(20, bool)]  # a gesture, then a walk
    c = restart_clock(base, 6, 2, cyclic)
    assert np.array_equal(c[:22], base[:22])  # the gesture's time runs on to the transition
    assert np.array_equal(c[18:22], base[18:22])  # the transition as it was
    second = c[22:]  # the walk: its own time from the transition's start (t = 4 at frame 22), restarted at 6
    assert second[0].tolist() == [4, 4, 0] and second[2].tolist() == [6, 0, 0.25]
    assert c[base[:, 2] > 0].tolist() == base[base[:, 2] > 0].tolist()


def test_bad_clocks_are_refused():
    with pytest.raises(ValueError, match=r"clock \[T, 3\]"):
        restart_clock(np.zeros((4, 2)), 6, 2)
    with pytest.raises(ValueError, match="restart_every"):
        restart_clock(plain_clock(4), 0, 2)
    with pytest.raises(ValueError, match="cyclic"):
        restart_clock(plain_clock(4), 6, 2, np.ones(3, bool))


def test_no_restart_is_cut_off_by_the_clips_end_or_a_transition():
    # restart_every 6, crossfade 2: a restart needs 2 + 4 frames inside the clip and free
    assert np.array_equal(restart_clock(plain_clock(11), 6, 2), plain_clock(11))  # 6 + 2 + 4 > 11
    assert restart_clock(plain_clock(12), 6, 2)[6].tolist() == [6, 0, 0.25]
    base = segment_clock([10, 20], 4, "linear")  # the transition at frames 8-11
    c = restart_clock(base, 6, 2)
    assert np.array_equal(c[:12], base[:12])  # frames 6-11 are not all free: no restart before the transition
