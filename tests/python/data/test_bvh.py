"""BVH reader: structure, channel orders, position channels, FK by hand, malformed input."""
import numpy as np
import pytest

from umcvae.data.bvh import BVHError, axis_rotation, parse_bvh_text, read_bvh

CHAIN = """HIERARCHY
ROOT A
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT B
  {
    OFFSET 0 10 0
    CHANNELS 3 Xrotation Yrotation Zrotation
    JOINT C
    {
      OFFSET 0 5 0
      CHANNELS 6 Yrotation Xposition Zrotation Yposition Zposition Xrotation
      End Site
      {
        OFFSET 1 0 0
      }
    }
  }
  JOINT D
  {
    OFFSET 2 0 0
    End Site
    {
      OFFSET 0 0 3
    }
  }
}
MOTION
Frames: 2
Frame Time: 0.05
1 2 3 90 0 0  90 0 0  0 0 0 5 0 0
0 0 0 0 0 0  0 0 0  0 0 0 7 0 0
"""


def test_structure():
    m = parse_bvh_text(CHAIN, "chain.bvh")
    assert m.names == ["A", "B", "C", "D"]
    assert m.parents.tolist() == [-1, 0, 1, 0]
    np.testing.assert_allclose(m.offsets, [[0, 0, 0], [0, 10, 0], [0, 5, 0], [2, 0, 0]])
    np.testing.assert_allclose(m.end_sites[2], [1, 0, 0])
    np.testing.assert_allclose(m.end_sites[3], [0, 0, 3])
    assert np.isnan(m.end_sites[0]).all()
    assert m.channels[3] == ()
    assert m.num_frames == 2 and m.frame_time == pytest.approx(0.05) and m.fps == pytest.approx(20)
    assert m.rotations.shape == (2, 4, 3, 3) and m.translations.shape == (2, 4, 3)


def test_fk_hand_computed():
    m = parse_bvh_text(CHAIN, "chain.bvh")
    p = m.global_positions()
    # Frame 0: root at (1,2,3) turned 90 deg about Z, so B's offset (0,10,0) -> (-10,0,0).
    np.testing.assert_allclose(p[0, 0], [1, 2, 3], atol=1e-9)
    np.testing.assert_allclose(p[0, 1], [-9, 2, 3], atol=1e-9)
    # B turns 90 deg about X: C's offset (0,5,0) -> (0,0,5); Rz(90) keeps z: C at (-9,2,8).
    np.testing.assert_allclose(p[0, 2], [-9, 2, 8], atol=1e-9)
    # D hangs off the root: Rz(90) (2,0,0) = (0,2,0).
    np.testing.assert_allclose(p[0, 3], [1, 4, 3], atol=1e-9)
    # Frame 1: no rotations; C's Yposition channel (7) replaces its OFFSET y (5).
    np.testing.assert_allclose(p[1, 2], [0, 17, 0], atol=1e-9)
    np.testing.assert_allclose(m.translations[1, 2], [0, 7, 0])


def test_channel_order_is_multiplication_order():
    base = """HIERARCHY
ROOT R
{
  OFFSET 0 0 0
  CHANNELS 2 %s
  End Site
  {
    OFFSET 1 0 0
  }
}
MOTION
Frames: 1
Frame Time: 0.1
90 90
"""
    xy = parse_bvh_text(base % "Xrotation Yrotation").rotations[0, 0]
    yx = parse_bvh_text(base % "Yrotation Xrotation").rotations[0, 0]
    # Rx(90) Ry(90) takes +X to +Y; Ry(90) Rx(90) takes it to -Z.
    np.testing.assert_allclose(xy @ [1, 0, 0], [0, 1, 0], atol=1e-12)
    np.testing.assert_allclose(yx @ [1, 0, 0], [0, 0, -1], atol=1e-12)
    np.testing.assert_allclose(axis_rotation("Z", 90) @ [1, 0, 0], [0, 1, 0], atol=1e-12)


def test_read_file_and_real_clip(real_clips, tmp_path):
    f = tmp_path / "chain.bvh"
    f.write_text(CHAIN)
    assert read_bvh(f).names[0] == "A"
    m = read_bvh(real_clips["dataset-2_walk_normal_001.bvh"])
    assert len(m.names) == 22 and m.names[1] == "Hips"
    assert all(len(c) == 6 for c in m.channels)
    head = m.global_positions()[:, m.index("Head")]
    assert 130 < head[0, 1] < 150  # head base at about 140 cm


def _broken(path, text, *expect):
    with pytest.raises(BVHError) as e:
        parse_bvh_text(text, path)
    msg = str(e.value)
    assert msg.startswith(path + ":"), msg
    for piece in expect:
        assert piece in msg, msg
    return e.value


def test_truncated_motion():
    text = CHAIN.rsplit("\n", 2)[0] + "\n"  # drop the last frame line
    err = _broken("t.bvh", text, "truncated MOTION", "expected 2 frames, found 1")
    assert err.line == 32
    _broken("t2.bvh", CHAIN.split("Frame Time")[0], "truncated MOTION", "Frame Time")


def test_wrong_value_count():
    text = CHAIN.replace("0 0 0 0 0 0  0 0 0  0 0 0 7 0 0", "0 0 0 0 0 0  0 0 0  0 0 0 7 0")
    err = _broken("count.bvh", text, "expected 15 values", "found 14")
    assert err.line == 33


def test_non_numeric_token():
    err = _broken("nan.bvh", CHAIN.replace("1 2 3 90", "1 2 x3 90"), "expected a number", "'x3'")
    assert err.line == 32
    err = _broken("off.bvh", CHAIN.replace("OFFSET 0 10 0", "OFFSET 0 ten 0"), "OFFSET of B", "'ten'")
    assert err.line == 8


def test_unbalanced_braces():
    missing_close = CHAIN.replace("  }\n  JOINT D", "  JOINT D", 1)
    _broken("open.bvh", missing_close, "unexpected end", "closing A")
    extra_close = CHAIN.replace("MOTION", "}\nMOTION")
    err = _broken("extra.bvh", extra_close, "unbalanced braces")
    assert err.line == 29


def test_unknown_channel():
    err = _broken("chan.bvh", CHAIN.replace("Zrotation Xrotation Yrotation", "Zrotation Wrotation Yrotation"),
                  "unknown channel name 'Wrotation'", "expected one of")
    assert err.line == 5


def test_zero_frames():
    text = CHAIN.replace("Frames: 2", "Frames: 0").rsplit("Frame Time", 1)[0] + "Frame Time: 0.05\n"
    err = _broken("zero.bvh", text, "at least one frame")
    assert err.line == 30


def test_other_problems():
    _broken("nomotion.bvh", CHAIN.split("MOTION")[0], "expected a 'MOTION'")
    _broken("more.bvh", CHAIN + "0 0 0 0 0 0  0 0 0  0 0 0 7 0 0\n", "found more lines")
    _broken("dt.bvh", CHAIN.replace("Frame Time: 0.05", "Frame Time: -1"), "positive frame time")
    _broken("frames.bvh", CHAIN.replace("Frames: 2", "Frames: two"), "integer frame count")
    _broken("root.bvh", CHAIN.replace("ROOT A", "JOINT A"), "expected 'ROOT'")


def test_byte_order_mark_is_accepted(tmp_path):
    path = tmp_path / "bom.bvh"
    path.write_bytes(b"\xef\xbb\xbf" + CHAIN.encode())
    assert read_bvh(path).names == ["A", "B", "C", "D"]
    assert parse_bvh_text("\ufeff" + CHAIN).num_frames == 2


def test_empty_file_says_so(tmp_path):
    for text in ("", "\n  \n"):
        (tmp_path / "empty.bvh").write_text(text)
        with pytest.raises(BVHError) as e:
            read_bvh(tmp_path / "empty.bvh")
        assert str(e.value) == f"{tmp_path / 'empty.bvh'}: the file is empty, expected a BVH file starting with 'HIERARCHY'"
        assert e.value.line is None


def test_non_utf8_byte_names_its_line(tmp_path):
    (tmp_path / "latin1.bvh").write_bytes(CHAIN.replace("JOINT D", "JOINT D\xe9").encode("latin-1"))
    with pytest.raises(BVHError, match=r"latin1\.bvh:20: expected UTF-8/ASCII text, found byte 0xe9"):
        read_bvh(tmp_path / "latin1.bvh")


def test_error_survives_pickling():
    """A worker process sends its exception back by pickle (umcvae.data.prepare --workers 2)."""
    import pickle
    err = _broken("t.bvh", CHAIN.rsplit("\n", 2)[0] + "\n", "truncated MOTION")
    back = pickle.loads(pickle.dumps(err))
    assert type(back) is BVHError and str(back) == str(err) and (back.path, back.line) == ("t.bvh", 32)
