#!/usr/bin/env bash
# Creates or refreshes .venv from export/requirements.txt when it is missing or stale.
set -euo pipefail
cd "$(dirname "$0")/.."
req=export/requirements.txt
stamp=.venv/.requirements.sha256
want=$(sha256sum "$req" | cut -d' ' -f1)
if [[ -x .venv/bin/python && -f $stamp && "$(cat "$stamp")" == "$want" ]]; then
  exit 0
fi
echo "[venv] creating .venv from $req" >&2
python3 -m venv .venv
.venv/bin/pip install -q --disable-pip-version-check -r "$req" 2> >(grep -v "is ignored: it is neither" >&2)
# export/ holds the umcvae package: put it on the venv's path (no build step needed).
site=$(.venv/bin/python -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')
echo "$(pwd)/export" > "$site/umcvae-src.pth"
echo "$want" > "$stamp"
