#!/usr/bin/env bash
# Every test suite of the project: Vitest (web), pytest (Python), browser end-to-end (Chromium).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/venv.sh
echo "== vitest =="
npx vitest run
echo "== pytest =="
.venv/bin/python -m pytest tests/python -q
if [[ -f scripts/e2e.sh ]]; then
  echo "== browser end-to-end =="
  bash scripts/e2e.sh
fi
