"""umcvae.evaluate.bank_choices: the four banks built from one set of window FiLM rows."""
import numpy as np

from umcvae.evaluate.bank_choices import bank_rows


def test_the_four_banks():
    rng = np.random.default_rng(0)
    clip_idx = np.repeat(np.arange(12), 5)  # 12 clips x 5 windows
    action = np.repeat(np.arange(12) % 3, 5)
    style = np.repeat(np.arange(12) % 2, 5)
    film = rng.normal(size=(60, 4)).astype(np.float32)
    f, a = bank_rows("window-all", film, action, style, clip_idx)
    assert len(f) == 60 and (a == action).all()
    f, a = bank_rows("sequence", film, action, style, clip_idx)
    assert len(f) == 12 and a.tolist() == (np.arange(12) % 3).tolist()
    assert np.allclose(f[7], film[35:40].mean(0), atol=1e-6)
    for choice in ("window-fps", "window-kmeans"):
        f, a = bank_rows(choice, film, action, style, clip_idx, per_group=3)
        assert len(f) == 6 * 3  # 3 actions x 2 styles, 3 each
        assert sorted(np.bincount(a).tolist()) == [6, 6, 6]
