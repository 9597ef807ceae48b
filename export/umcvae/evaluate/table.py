"""The metrics table in markdown, and its place in the README between two markers."""
import re

START, END = "<!-- metrics:start -->", "<!-- metrics:end -->"
ROW_TITLES = {
    "real": "Real data (test vs train)",
    "umcvae": "UM-CVAE (shipped model: ONNX decoder + FiLM bank)",
    "umcvae_equal_budget": "UM-CVAE, equal budget",
    "wo_in": "w/o IN, equal budget",
    "wo_film": "w/o FiLM (ACTOR's action bias), equal budget",
    "wo_lr": "w/o LR, equal budget",
}


def fmt(cell: dict, scale: float = 1.0, digits: int = 3) -> str:
    return f"{cell['mean'] * scale:.{digits}f} ± {cell['ci95'] * scale:.{digits}f}"


def markdown_table(result: dict) -> str:
    lines = [
        f"Recognizer accuracy on real test windows: {result['recognizer']['acc_real_test'] * 100:.1f}%. "
        f"{result['protocol']['repetitions']} repetitions, mean ± 1.96 std / sqrt(n); "
        f"windows of {result['protocol']['length_frames']} frames.",
        "",
        "| model | train min | FID_tr ↓ | FID_te ↓ | Acc % ↑ | Div → | MM → |",
        "| --- | --- | --- | --- | --- | --- | --- |",
    ]
    for row in result["rows"]:
        minutes = "" if row.get("train_minutes") is None else f"{row['train_minutes']:.0f}"
        lines.append(f"| {ROW_TITLES.get(row['name'], row['name'])} | {minutes} | {fmt(row['fid_tr'])} | "
                     f"{fmt(row['fid_te'])} | {fmt(row['acc'], 100, 1)} | {fmt(row['div'])} | {fmt(row['mm'])} |")
    for missing in result.get("missing_rows", []):
        lines.append(f"| {ROW_TITLES.get(missing, missing)} | not trained yet | | | | | |")
    return "\n".join(lines)


def replace_between_markers(text: str, body: str) -> str:
    pattern = re.compile(re.escape(START) + ".*?" + re.escape(END), re.S)
    if not pattern.search(text):
        raise ValueError(f"README has no {START} ... {END} block to fill")
    return pattern.sub(lambda _: f"{START}\n{body}\n{END}", text)
