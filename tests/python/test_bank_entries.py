"""The compact film_bank.entries of manifest.json (umcvae.bank_entries): rows round-trip, and the
shipped manifest's block expands to one row per bank entry."""
import json
import os

import pytest

from umcvae.bank_entries import compact_entries, expand_entries, front_code, front_decode, runs, unrun

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def test_runs_round_trip():
    assert runs([0, 0, 1, 1, 1, 0]) == [0, 2, 1, 3, 0, 1]
    assert unrun([0, 2, 1, 3, 0, 1], 6) == [0, 0, 1, 1, 1, 0]
    assert runs([]) == []
    with pytest.raises(ValueError):
        unrun([0, 2], 3)


def test_front_coding_round_trip():
    names = ["a_walk_001.bvh", "a_walk_002.bvh", "a_run_001.bvh", "b.bvh", "a_run_001.bvh"]
    suffix, text = front_code(names)
    assert suffix == ".bvh" and text.split("\n")[:2] == ["0:a_walk_001", "9:2"]
    assert front_decode(suffix, text, len(names)) == names
    assert front_decode(*front_code(["x", "x:y", ""]), 3) == ["x", "x:y", ""]  # ":" in a name, an empty name
    with pytest.raises(ValueError):
        front_code(["a\nb"])


def test_compact_block_round_trips_rows():
    rows = [{"action": a, "style": s, "clip": f"clip_{a}_{s}_{i:03d}.bvh", "start": -1 if i % 3 else 8}
            for i, (a, s) in enumerate([(0, 0), (0, 0), (0, 1), (1, 1), (1, 2), (2, 0)])]
    block = compact_entries(*([r[k] for r in rows] for k in ("action", "style", "clip", "start")))
    assert block["format"] == "columns/1"
    assert expand_entries(block, len(rows)) == rows
    assert expand_entries(rows, len(rows)) == rows  # an older export's list of objects
    with pytest.raises(ValueError):
        expand_entries({**block, "format": "columns/9"}, len(rows))


def test_shipped_manifest_is_small_and_expands():
    path = os.path.join(ROOT, "public", "models", "manifest.json")
    with open(path) as f:
        manifest = json.load(f)
    bank = manifest["film_bank"]
    rows = expand_entries(bank["entries"], bank["count"])
    assert len(rows) == bank["count"] and all(r["clip"].endswith(".bvh") for r in rows)
    assert len(json.dumps(bank["entries"])) < 0.2 * len(json.dumps(rows))
    assert os.path.getsize(path) < 120_000


def test_shared_fixture_is_what_the_export_writes():
    """tests/fixtures/bank_entries.json: the page's loader expands the same block (bankEntries.test.ts)."""
    with open(os.path.join(ROOT, "tests", "fixtures", "bank_entries.json")) as f:
        fixture = json.load(f)
    rows = fixture["rows"]
    assert compact_entries(*([r[k] for r in rows] for k in ("action", "style", "clip", "start"))) == fixture["block"]
