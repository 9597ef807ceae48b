"""umcvae.schedule: a sequence's per-frame FiLM schedule, placed as the page's (web/generator/schedule.ts)."""
import numpy as np
import pytest

from umcvae.schedule import frame_weights, layout, schedule


def test_schedule_is_the_pages():
    """The placement web/generator/schedule.ts tests: centred on the seam, clipped to neighbours."""
    src, w = frame_weights([60, 60, 40], 12, "smooth")
    assert len(src) == 160
    assert [src[i] for i in (0, 53, 54, 65, 66, 159)] == [0, 0, 0, 0, 1, 2]
    assert w[53] == 0 and w[66] == 0 and 0 < w[54] < w[60] < w[65] < 1
    assert w[54] + w[65] == pytest.approx(1)
    assert layout([60, 20, 40], 30)[1] == [(60, 20), (80, 20)]
    rows = np.array([[1.0], [5.0], [3.0]])
    s = schedule(rows, [60, 60, 40], 12, "linear")
    assert s[0, 0] == 1 and s[70, 0] == 5 and s[159, 0] == 3 and 1 < s[60, 0] < 5
