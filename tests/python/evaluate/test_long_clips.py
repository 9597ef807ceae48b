"""umcvae.evaluate.long_clips: the 64-frame windows up to frame 300, the root's path, the table, the figure."""
import json

import numpy as np

from umcvae.evaluate.long_clips import held_frames, limb_checks, limb_moves, main_table, of_models, path_checks, windows_of
from umcvae.skeleton import SMPL_JOINTS


def test_windows_are_back_to_back_and_the_last_ends_with_the_clip():
    assert windows_of(300) == [(0, 64), (64, 128), (128, 192), (192, 256), (236, 300)]
    assert windows_of(128) == [(0, 64), (64, 128)]
    assert windows_of(64) == [(0, 64)]


def walker(frames: int, step: float, back_at: int | None = None) -> np.ndarray:
    """[frames, 147]: facing +Z (identity root), moving `step` m a frame along +Z; one frame back."""
    pose = np.zeros((frames, 147), np.float32)
    pose[:, :144] = np.tile([1, 0, 0, 0, 1, 0], 24)
    moves = np.full(frames, step)
    if back_at is not None:
        moves[back_at] = -0.2
    pose[:, 146] = np.cumsum(moves) - moves[0]
    return pose


def test_path_checks_find_the_lurch_and_the_slide_back():
    poses = np.stack([walker(40, 0.05), walker(40, 0.05, back_at=20)])
    real = {"walk": {"step_p99_cm": 10.0}, "run": {"step_p99_cm": 10.0}}
    out = path_checks(poses, np.array([0, 1]), ["walk", "run"], real)
    assert out["walk"] == {"largest_step_cm": 5.0, "over_real_p99": 0.5, "least_heading_move_cm": 20.0}
    assert out["run"]["largest_step_cm"] == 20.0 and out["run"]["least_heading_move_cm"] < -4


def result_of(names, windows) -> dict:
    return {"protocol": {"frames": 128, "n": 2, "seed": 0}, "names": names, "train_frames_max": 160,
            "windows": windows, "path": {n: {"largest_step_cm": 5.0, "over_real_p99": 0.5, "least_heading_move_cm": 1.0}
                                         for n in names}}


def test_the_table_has_a_row_per_window_and_a_path_row_per_action():
    names = ["walk", "run", "wave-right-hand", "raise-up-left-hand"]
    r = {"walk": {"ankles": 0.9, "steps_per_s": 1.0, "root_speed": 0.8}, "run": {"ankles": 1.1, "steps_per_s": 1.2, "root_speed": 1.0},
         "wave-right-hand": {"wrists": 0.5, "swings_per_s": 0.8, "root_speed": 2.0},
         "raise-up-left-hand": {"wrists": 1.0, "root_speed": 1.0}}
    acc = {n: 0.5 for n in names}
    table = main_table(result_of(names, [{"frames": [0, 64], "accuracy": 0.5, "ratios": r, "accuracy_by_action": acc},
                                         {"frames": [64, 128], "accuracy": 0.25, "ratios": r, "accuracy_by_action": acc}]))
    lines = table.splitlines()
    assert lines[0].startswith("| frames | accuracy | walk, run: limb / steps or swings / root speed |")
    assert lines[2] == "| 0-64 | 50% | 1.00 / 1.10 / 0.90 | 0.50 / 0.80 / 2.00 | 1.00 / - / 1.00 |"
    assert lines[3].startswith("| 64-128 | 25% |")
    assert "| walk | 5.0 | 0.50 | 1.0 | - | - |" in lines  # a result saved before the limb check
    limbs = {n: {"largest_limb_move_cm": 3.0, "limb_over_real_p99": 1.5} for n in names}
    table = main_table({**result_of(names, [{"frames": [0, 64], "accuracy": 0.5, "ratios": r, "accuracy_by_action": acc}]),
                        "limbs": limbs})
    assert "| walk | 5.0 | 0.50 | 1.0 | 3.0 | 1.50 |" in table.splitlines()


def test_limb_checks_find_the_hand_that_drops_in_a_frame():
    """The largest one-frame move of the action's limb (wrists for hand actions, ankles for
    locomotion) relative to the pelvis, over the real p99: a body walking on with a still hand
    scores 0, a hand that drops 12 cm in one frame 12 cm."""
    frames = 30
    joints = np.zeros((2, frames, 24, 3), np.float32)
    joints[:, :, :, 2] = np.linspace(0, 3, frames)[None, :, None]  # the whole body walks on: no limb move
    joints[1, 15:, SMPL_JOINTS.index("right_wrist"), 1] -= 0.12  # the second clip's hand drops at frame 15
    moves = limb_moves(joints, "wrists")
    assert moves.shape == (2, frames - 1) and np.allclose(moves[0], 0, atol=1e-6)
    assert np.isclose(moves[1].max(), 0.12, atol=1e-6) and int(moves[1].argmax()) == 14
    poses = np.zeros((2, frames, 147))
    poses[1, :, 0] = 1  # which clip's joints the stand-in forward kinematics gives
    out = limb_checks(poses, np.array([0, 1]), ["walk", "wave-right-hand"],
                      lambda p: joints[p[:, 0, 0].astype(int)], {"walk": 2.0, "wave-right-hand": 4.0})
    assert out["walk"] == {"largest_limb_move_cm": 0.0, "limb_over_real_p99": 0.0}  # its ankles, still
    assert out["wave-right-hand"] == {"largest_limb_move_cm": 12.0, "limb_over_real_p99": 3.0}


def test_render_writes_the_table_and_the_figure_and_names_a_bad_file(tmp_path, capsys):
    from umcvae.evaluate.long_clips import main
    r = {"walk": {"ankles": 0.9, "steps_per_s": 1.0, "root_speed": 1.0}}
    saved = tmp_path / "long.json"
    saved.write_text(json.dumps(result_of(["walk"], [{"frames": [0, 64], "accuracy": 1.0, "ratios": r,
                                                      "accuracy_by_action": {"walk": 1.0}}])))
    readme = tmp_path / "results.md"
    readme.write_text("before\n<!-- long-clips:start -->\nold\n<!-- long-clips:end -->\nafter\n")
    figure = tmp_path / "long.png"
    assert main(["--render", str(saved), "--readme", str(readme), "--figure", str(figure)]) == 0
    text = readme.read_text()
    assert "old" not in text and "| 0-64 | 100% | 0.90 / 1.00 / 1.00 |" in text and text.endswith("after\n")
    assert figure.stat().st_size > 5000
    plain = tmp_path / "plain.md"
    plain.write_text("no markers\n")
    assert main(["--render", str(saved), "--readme", str(plain)]) == 2
    assert "long-clips:start" in capsys.readouterr().err and plain.read_text() == "no markers\n"
    saved.write_text("{}")
    assert main(["--render", str(saved)]) == 2
    assert "not a long-clips result" in capsys.readouterr().err


def test_held_frames_is_the_end_of_the_windows_that_keep_the_first_ones_accuracy():
    def result(accs, sha="abc"):
        frames = [(0, 64), (64, 128), (128, 192), (192, 256), (236, 300)]
        return {"protocol": {"decoder_sha256": sha},
                "windows": [{"frames": list(f), "accuracy": a} for f, a in zip(frames, accs)]}
    assert held_frames(result([0.99, 0.97, 0.96, 0.95, 0.95]), "abc") == 300
    assert held_frames(result([0.99, 0.97, 0.90, 0.99, 0.99]), "abc") == 128  # a gap ends it
    assert held_frames(result([0.99, 0.42, 0.38, 0.40, 0.42]), "abc") == 64
    assert held_frames(result([0.99, 0.99, 0.99, 0.99, 0.99]), "another decoder") is None
    assert held_frames({"protocol": {"decoder_sha256": "abc"}, "windows": []}, "abc") is None


def test_a_saved_result_is_kept_only_for_the_decoder_it_was_measured_on(tmp_path):
    models = tmp_path / "models"
    models.mkdir()
    (models / "manifest.json").write_text(json.dumps({"decoder": {"file": "decoder.onnx"},
                                                      "files": {"decoder.onnx": {"sha256": "abc"}}}))
    saved = tmp_path / "long_clips.json"
    assert of_models(str(saved), str(models)) is None  # none saved
    ours = {"protocol": {"decoder_sha256": "abc"}, "windows": [{"frames": [0, 64], "accuracy": 0.9}]}
    saved.write_text(json.dumps(ours))
    assert of_models(str(saved), str(models)) == ours
    saved.write_text(json.dumps({**ours, "protocol": {"decoder_sha256": "another"}}))
    assert of_models(str(saved), str(models)) is None


def test_read_as_is_the_most_given_label_and_its_share():
    from umcvae.evaluate.long_clips import read_as
    assert read_as(np.array([1, 1, 0, 1]), ["walk", "run"]) == ["run", 0.75]
    assert read_as(np.array([0]), ["walk", "run"]) == ["walk", 1.0]


def test_the_action_table_sets_each_window_beside_the_real_clips_that_reach_it():
    from umcvae.evaluate.long_clips import action_table
    names = ["walk", "walk-turn-left"]
    windows = [{"frames": [0, 64], "accuracy_by_action": {"walk": 1.0, "walk-turn-left": 0.9},
                "read_as": {"walk": ["walk", 1.0], "walk-turn-left": ["walk-turn-left", 0.9]}},
               {"frames": [64, 128], "accuracy_by_action": {"walk": 0.96, "walk-turn-left": 0.0},
                "read_as": {"walk": ["walk", 0.96], "walk-turn-left": ["walk", 0.83]}}]
    real = [{"frames": [0, 64], "by_action": {"walk": {"accuracy": 1.0, "clips": 35, "read_as": ["walk", 1.0]},
                                               "walk-turn-left": {"accuracy": 0.94, "clips": 47, "read_as": ["walk-turn-left", 0.94]}}},
            {"frames": [64, 128], "by_action": {"walk": {"accuracy": 1.0, "clips": 34, "read_as": ["walk", 1.0]}}}]
    lines = action_table({"names": names, "windows": windows, "real_windows": real}).splitlines()
    assert lines[0] == "| action | 0-64 | 64-128 |"
    assert lines[2] == "| walk | 100%; real 100% of 35 | 96%; real 100% of 34 |"
    assert lines[3] == "| walk-turn-left | 90%; real 94% of 47 | 0% (walk 83%); real: none this long |"
    # main_table carries it when the result has the real windows
    full = result_of(names, [dict(w, accuracy=0.5, ratios={n: {"ankles": 1.0, "steps_per_s": 1.0, "root_speed": 1.0} for n in names})
                             for w in windows])
    assert "| walk-turn-left | 90%" in main_table(dict(full, real_windows=real))


def test_heading_follows_the_root_about_the_vertical_from_frame_0():
    from umcvae.evaluate.long_clips import heading
    pose = walker(5, 0.05)[None].repeat(1, 0)
    angles = np.radians([0, 30, 90, 170, 200])  # past 180: unwrapped, not folded back
    c, s = np.cos(angles), np.sin(angles)
    # rot6d holds the rotation matrix's first two columns: Ry's are (c, 0, -s) and (0, 1, 0)
    pose[0, :, 0:6] = np.stack([c, 0 * c, -s, 0 * c, 1 + 0 * c, 0 * c], axis=1)
    assert np.allclose(heading(pose)[0], [0, 30, 90, 170, 200], atol=1e-4)
