"""prepare: missing data message, unpacking from an archive, end-to-end on a few real clips."""
import io
import tarfile

import numpy as np
import pytest

from umcvae.data import prepare
from umcvae.data.bvh import read_bvh
from umcvae.data.dataset import load_dataset


def test_missing_source_says_where_to_get_data(tmp_path, capsys):
    rc = prepare.main(["--source", str(tmp_path / "nowhere"), "--cache", str(tmp_path / "c"),
                       "--out", str(tmp_path / "out"), "--only", "bandai10"])
    assert rc == 2
    err = capsys.readouterr().err
    assert "BandaiNamcoResearchInc/Bandai-Namco-Research-Motiondataset" in err
    assert "nowhere" in err


def test_clip_names():
    c = prepare.parse_clip_name(prepare.Path("dataset-1_walk-back_not-confident_003.bvh"))
    assert (c.part, c.content, c.style) == (1, "walk-back", "not-confident")
    with pytest.raises(ValueError):
        prepare.parse_clip_name(prepare.Path("walk.bvh"))


def test_end_to_end_from_archive(real_clips, tmp_path, capsys):
    """A tiny archive in the real layout -> unpacked to the cache -> bandai10.npz."""
    src = tmp_path / "src"
    src.mkdir()
    folder = prepare.PARTS[2]
    with tarfile.open(src / f"{folder}.tar.gz", "w:gz") as tar:
        for name, path in real_clips.items():
            tar.add(path, arcname=f"{folder}/data/{name}")
        info = tarfile.TarInfo(f"{folder}/data/dataset-2_walk_normal_999.json")
        info.size = 2
        tar.addfile(info, io.BytesIO(b"{}"))  # a label without its .bvh: skipped
    out = tmp_path / "out"
    rc = prepare.main(["--source", str(src), "--cache", str(tmp_path / "cache"), "--out", str(out),
                       "--only", "bandai10", "--workers", "1"])
    assert rc == 0
    assert (tmp_path / "cache" / folder / "data" / "dataset-2_walk_normal_001.bvh").is_file()
    text = capsys.readouterr().out
    assert "fidelity over dataset-2" in text and "dataset-2_walk_normal_999.bvh" in text
    d = load_dataset(out / "bandai10.npz")
    assert d.num_clips == len(real_clips) and d.fps == 20.0
    assert d.action_names == list(prepare.BANDAI10_ACTIONS)
    assert sorted(d.clip_name) == sorted(real_clips)
    walk = d.clip_name.index("dataset-2_walk_normal_001.bvh")
    assert d.action_names[d.action[walk]] == "walk" and d.style_names[d.style[walk]] == "normal"
    wl, wr = (d.action_names.index(n) for n in ("wave-left-hand", "wave-right-hand"))
    assert d.mirror_action[wl] == wr and d.mirror_action[wr] == wl
    for name, length in zip(d.clip_name, d.clip_length):  # 30 -> 20 fps over the same duration
        t = read_bvh(real_clips[name]).num_frames
        assert length == (t - 1) * 2 // 3 + 1
    # A second run reuses the unpacked cache and writes the same file contents.
    first = np.load(out / "bandai10.npz")["frames"]
    assert prepare.main(["--source", str(src), "--cache", str(tmp_path / "cache"), "--out",
                         str(out), "--only", "bandai10", "--workers", "1"]) == 0
    np.testing.assert_array_equal(np.load(out / "bandai10.npz")["frames"], first)
