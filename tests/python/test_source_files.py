"""The repository's size rules: no source or test file over 400 lines (one concept per module) and a
README of at most 16 kB (a product page; the long tables live in docs/)."""
import os

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
MAX_LINES = 400
README_BYTES = 16_000
SOURCE_DIRS = ("web", "export/umcvae", "tests", "scripts")
SOURCE_ENDINGS = (".py", ".ts", ".mjs", ".js", ".sh")
SKIP_DIRS = {"fixtures", "node_modules", "__pycache__"}


def source_files():
    for top in SOURCE_DIRS:
        for folder, dirs, files in os.walk(os.path.join(REPO, top)):
            dirs[:] = [d for d in dirs if d not in SKIP_DIRS]
            yield from (os.path.join(folder, f) for f in files if f.endswith(SOURCE_ENDINGS))


def test_no_source_file_is_over_400_lines():
    files = list(source_files())
    assert len(files) > 100  # the walk found the tree
    long = {}
    for path in files:
        with open(path, encoding="utf-8") as f:
            n = sum(1 for _ in f)
        if n > MAX_LINES:
            long[os.path.relpath(path, REPO)] = n
    assert not long, f"over {MAX_LINES} lines (split by concept): {long}"


def test_the_readme_is_at_most_16_kb():
    assert os.path.getsize(os.path.join(REPO, "README.md")) <= README_BYTES


def test_no_code_outside_data_names_a_dataset():
    """Action sets and datasets come from the data, the configs and the manifest: outside
    umcvae/data only command-line defaults and usage lines name the shipped dataset."""
    named = []
    for path in source_files():
        rel = os.path.relpath(path, REPO)
        if not (rel.startswith("web" + os.sep) or rel.startswith(os.path.join("export", "umcvae"))):
            continue
        if rel.startswith(os.path.join("export", "umcvae", "data")):
            continue
        with open(path, encoding="utf-8") as f:
            for i, line in enumerate(f, 1):
                text = line.strip().strip("`")
                usage = text.startswith(("python -m", "[--", "Retrain: `python -m")) or "add_argument(" in text
                if "bandai10" in line and not usage:
                    named.append(f"{rel}:{i}: {text}")
    assert not named, "a dataset named in code (move it to the data, a config or export/models.json):\n" + "\n".join(named)
