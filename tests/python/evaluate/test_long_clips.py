"""umcvae.evaluate.long_clips: the windows past the training length, both clocks, the table."""
import os

import numpy as np

from umcvae.evaluate.long_clips import decode, main_table, windows_of

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
MODELS = os.path.join(REPO, "public", "models")


def test_windows_are_64_frames_4_apart_and_inside_the_clip():
    assert windows_of(200) == [(0, 64), (68, 132), (136, 200)]
    assert windows_of(64) == [(0, 64)]
    assert windows_of(131) == [(0, 64)]


def test_the_page_clock_changes_only_the_cyclic_actions_and_only_after_the_first_restart():
    from umcvae.evaluate.generators import OnnxGenerator
    gen = OnnxGenerator(MODELS, threads=1)
    assert gen.clock is not None and gen.cyclic  # the shipped manifest restarts its cyclic actions
    names = [a["name"] for a in gen.manifest["actions"]]
    cyclic = sorted(gen.cyclic)[0]
    other = next(i for i in range(len(names)) if i not in gen.cyclic)
    actions = np.array([cyclic, other])
    page = decode(gen, actions, 80, True, np.random.default_rng(0))
    plain = decode(gen, actions, 80, False, np.random.default_rng(0))
    every = gen.clock["restart_every"]
    np.testing.assert_allclose(page[:, :every], plain[:, :every], atol=1e-5)  # the same draws
    np.testing.assert_allclose(page[1], plain[1], atol=1e-5)  # a non-cyclic action keeps its clock
    assert np.abs(page[0, every:] - plain[0, every:]).max() > 1e-3


def test_the_table_has_a_row_per_window_and_clock():
    names = ["walk", "run", "wave-right-hand", "raise-up-left-hand"]
    r = {"walk": {"ankles": 0.9, "steps_per_s": 1.0}, "run": {"ankles": 1.1, "steps_per_s": 1.2},
         "wave-right-hand": {"wrists": 0.5, "swings_per_s": 0.8}, "raise-up-left-hand": {"wrists": 1.0}, "skating": 2.0}
    result = {"frames": 132, "names": names, "page": [{"accuracy": 0.5, "ratios": r}] * 2,
              "plain": [{"accuracy": 0.25, "ratios": r}] * 2}
    table = main_table(result).splitlines()
    assert len(table) == 2 + 4
    assert table[2] == "| 0-64 | page | 50% | 1.00 | 1.10 | - | 0.50 | 0.80 | 1.00 |"
    assert table[5].startswith("| 68-132 | plain | 25% |")


def test_render_fills_the_readme_between_its_markers_and_names_a_bad_file(tmp_path, capsys):
    import json

    from umcvae.evaluate.long_clips import main
    names = ["walk"]
    r = {"walk": {"ankles": 0.9, "steps_per_s": 1.0}}
    result = {"frames": 64, "names": names, "page": [{"accuracy": 1.0, "ratios": r}], "plain": [{"accuracy": 0.5, "ratios": r}]}
    saved = tmp_path / "long.json"
    saved.write_text(json.dumps(result))
    readme = tmp_path / "README.md"
    readme.write_text("before\n<!-- long-clips:start -->\nold\n<!-- long-clips:end -->\nafter\n")
    assert main(["--render", str(saved), "--readme", str(readme)]) == 0
    text = readme.read_text()
    assert "old" not in text and "| 0-64 | page | 100% | 0.90 | 1.00 |" in text and text.endswith("after\n")
    plain = tmp_path / "plain.md"
    plain.write_text("no markers\n")
    assert main(["--render", str(saved), "--readme", str(plain)]) == 2
    assert "long-clips:start" in capsys.readouterr().err and plain.read_text() == "no markers\n"
    saved.write_text("{}")
    assert main(["--render", str(saved)]) == 2
    assert "not a long-clips result" in capsys.readouterr().err
