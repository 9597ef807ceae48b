"""python -m umcvae.bench --no-web: the torch eager and native onnxruntime columns that `npm run bench`
(scripts/bench-threads.mjs) sets beside the web runtime's thread counts, without starting node."""
import json
import os

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def test_no_web_reports_torch_and_onnxruntime_only(capsys, monkeypatch):
    from umcvae import bench
    monkeypatch.setattr(bench, "run_web", lambda *a: (_ for _ in ()).throw(AssertionError("node was started")))
    assert bench.main(["--no-web", "--repeats", "1",
                       "--decoder", os.path.join(ROOT, "public", "models", "decoder.onnx"),
                       "--checkpoint", os.path.join(ROOT, "export", "checkpoints", "umcvae_bandai10.pt")]) == 0
    rows = json.loads(capsys.readouterr().out.strip().splitlines()[-1])["results"]
    assert [(r["B"], r["T"]) for r in rows] == list(bench.CASES)
    assert all(r["torch_ms"] > 0 and r["ort_ms"] > 0 and r["web_ms"] is None for r in rows)
