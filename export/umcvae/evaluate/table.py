"""The metrics table in markdown, and its place in the README between two markers."""
import re

from umcvae.data.action_kinds import KINDS, of_kind

START, END = "<!-- metrics:start -->", "<!-- metrics:end -->"
ROW_TITLES = {
    "real": "Real data (test vs train)",
    "umcvae": "UM-CVAE (shipped model: ONNX decoder + FiLM bank)",
    "umcvae_no_lock": "the shipped decoder without the foot lock",
    "umcvae_equal_budget": "UM-CVAE as in the paper, equal budget",
    "shipped_equal_budget": "UM-CVAE with the shipped switches, equal budget",
    "wo_in": "shipped switches w/o IN, equal budget",
    "wo_film": "shipped switches w/o FiLM (ACTOR's action bias), equal budget",
    "wo_lr": "shipped switches w/o LR, equal budget",
}


def title(row: dict) -> str:
    base = ROW_TITLES.get(row["name"], row["name"])
    return base[:-1] + " + foot lock)" if row.get("foot_lock") and base.endswith(")") else base


def fmt(cell: dict, scale: float = 1.0, digits: int = 3) -> str:
    return f"{cell['mean'] * scale:.{digits}f} ± {cell['ci95'] * scale:.{digits}f}"


def markdown_table(result: dict) -> str:
    lines = [
        f"Recognizer accuracy on real test windows: {result['recognizer']['acc_real_test'] * 100:.1f}%. "
        f"{result['protocol']['repetitions']} repetitions, mean ± 1.96 std / sqrt(n); "
        f"windows of {result['protocol']['length_frames']} frames.",
        "",
        "| model | train min | steps | FID_tr ↓ | FID_te ↓ | Acc % ↑ | Div → | MM → |",
        "| --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for row in result["rows"]:
        minutes = "" if row.get("train_minutes") is None else f"{row['train_minutes']:.0f}"
        steps = "" if row.get("train_steps") is None else f"{row['train_steps']:,}"
        lines.append(f"| {title(row)} | {minutes} | {steps} | {fmt(row['fid_tr'])} | "
                     f"{fmt(row['fid_te'])} | {fmt(row['acc'], 100, 1)} | {fmt(row['div'])} | {fmt(row['mm'])} |")
    for missing in result.get("missing_rows", []):
        lines.append(f"| {ROW_TITLES.get(missing, missing)} | not trained yet | | | | | | |")
    lines += dynamics_table(result["rows"])
    if result.get("compliance"):
        lines += ["", "Where the action comes from (`python -m umcvae.evaluate.compliance`): recognizer accuracy on "
                  "decodings of one real training window x per clip, FiLM(x) with z = mu(x) (recon), z ~ N(0, I) "
                  "(prior: the inference path), z = 0, or z = mu(y) of a window y of another action (swap, scored "
                  "against x's action and against y's).", "",
                  "| checkpoint | steps | recon % | prior % | z = 0 % | swap: FiLM's action % | swap: z's action % |",
                  "| --- | --- | --- | --- | --- | --- | --- |"]
        for c in result["compliance"]:
            pct = lambda k: f"{c[k] * 100:.1f}"  # noqa: E731
            lines.append(f"| {c['checkpoint']} | {c['steps']:,} | {pct('acc_recon')} | {pct('acc_prior')} | "
                         f"{pct('acc_zero')} | {pct('acc_swap')} | {pct('acc_swap_vs_z_source')} |")
    return "\n".join(lines)


# the dynamics table's columns: each kind's limb speed, then each kind's rate (umcvae.data.action_kinds)
_RATE_WORDS = {"steps_per_s": "steps/s", "swings_per_s": "swings/s"}
DYNAMICS_GROUPS = (tuple((f"{k['title']}: {k['limb']}", of_kind(kind), k["limb"]) for kind, k in KINDS.items())
                   + tuple((f"{kind}: {_RATE_WORDS[k['rate']]}", of_kind(kind), k["rate"]) for kind, k in KINDS.items() if k["rate"]))


def dynamics_table(rows: list[dict]) -> list[str]:
    """Each row's dynamics (umcvae.evaluate.dynamics): group means of limb speed (cm/frame) and steps
    per second, the foot skating ratio, and each value's ratio to the real row's in parentheses."""
    real = next((r["dynamics"] for r in rows if r["name"] == "real" and "dynamics" in r), None)
    if real is None:
        return []

    def group(dyn: dict, actions, key) -> float | None:
        vals = [dyn[a][key] for a in actions if a in dyn and key in dyn[a]]
        return sum(vals) / len(vals) if vals else None

    lines = ["", "Dynamics (`umcvae.evaluate.dynamics`; ratio to real data in parentheses): limb speed relative to "
             "the pelvis in cm per frame, alternating steps per second, the waving wrist's swings per second, foot skating ratio "
             "(foot heights above each clip's lowest joint, as the page grounds each clip).", "",
             "| model | " + " | ".join(g[0] for g in DYNAMICS_GROUPS) + " | foot skating % |",
             "| --- |" + " --- |" * (len(DYNAMICS_GROUPS) + 1)]
    for row in rows:
        if "dynamics" not in row:
            continue
        dyn, cells = row["dynamics"], []
        for _, actions, key in DYNAMICS_GROUPS:
            value, ref = group(dyn, actions, key), group(real, actions, key)
            cells.append("" if value is None else f"{value:.2f}" if row["name"] == "real" or not ref
                         else f"{value:.2f} ({value / ref:.2f}x)")
        skate, ref = dyn["all"]["skating"], real["all"]["skating"]
        cells.append(f"{skate * 100:.1f}" if row["name"] == "real" or not ref else f"{skate * 100:.1f} ({skate / ref:.2f}x)")
        lines.append(f"| {title(row)} | " + " | ".join(cells) + " |")
    return lines


def replace_between_markers(text: str, body: str, start: str = START, end: str = END) -> str:
    """text with the block between the two marker lines replaced by body (ValueError without them)."""
    pattern = re.compile(re.escape(start) + ".*?" + re.escape(end), re.S)
    if not pattern.search(text):
        raise ValueError(f"README has no {start} ... {end} block to fill")
    return pattern.sub(lambda _: f"{start}\n{body}\n{end}", text)


def fill_between_markers(path: str, body: str, start: str = START, end: str = END) -> None:
    """Rewrite the file at `path` (atomically) with the block between its two marker lines replaced
    by body (ValueError without them, the file left as it was)."""
    from umcvae.io_utils import atomic_write_bytes
    with open(path) as f:
        text = f.read()
    atomic_write_bytes(path, replace_between_markers(text, body, start, end).encode())

