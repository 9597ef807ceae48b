#!/usr/bin/env bash
# Browser end-to-end tests: build the site, serve it with `vite preview` on 127.0.0.1:4173,
# run tests/e2e/studio.e2e.mjs in headless Chromium (/usr/bin/chromium), stop the server;
# then issue 8's tests/e2e/share.e2e.mjs, issue 17's tests/e2e/sequence.e2e.mjs and issue 35's
# tests/e2e/teach.e2e.mjs and issue 34's tests/e2e/models.e2e.mjs (they serve dist/ themselves); issue 36's
# tests/e2e/threads.e2e.mjs uses both.
# Screenshots land in test-results/ (git-ignored).
set -euo pipefail
cd "$(dirname "$0")/.."
PORT="${E2E_PORT:-4173}"
if [[ ! -f public/models/manifest.json ]]; then
  echo "e2e skipped: public/models/manifest.json does not exist yet (run python -m umcvae.export)"
  exit 0
fi
mkdir -p test-results
npx vite build --logLevel warn
# node runs vite directly (no npx wrapper), so $! is the server itself and the trap stops it.
node node_modules/vite/bin/vite.js preview --strictPort --host 127.0.0.1 --port "$PORT" >test-results/preview.log 2>&1 &
SERVER=$!
trap 'kill "$SERVER" 2>/dev/null || true' EXIT
for _ in $(seq 1 50); do
  if node -e "fetch('http://127.0.0.1:$PORT/').then(r=>process.exit(r.ok?0:1)).catch(()=>process.exit(1))"; then break; fi
  sleep 0.2
done
if ! kill -0 "$SERVER" 2>/dev/null; then
  echo "e2e: vite preview did not start on 127.0.0.1:$PORT (set E2E_PORT to another port); its log:" >&2
  cat test-results/preview.log >&2
  exit 1
fi
status=0
E2E_URL="http://127.0.0.1:$PORT/" node tests/e2e/studio.e2e.mjs || status=1
# Issue 36's threads: preview (headers) at 1 and 2 threads with parity, dist/ with no headers (the
# service worker's one reload), and service workers blocked (one thread).
E2E_URL="http://127.0.0.1:$PORT/" E2E_DIST=dist node tests/e2e/threads.e2e.mjs || status=1
# Issue 8's checks (sharing, downloads, sub-path, phone) serve dist/ themselves.
if [[ -f tests/e2e/share.e2e.mjs ]]; then
  E2E_DIST=dist node tests/e2e/share.e2e.mjs || status=1
fi
# Issue 17's action sequences (the link, seams, timeline, exports) serve dist/ themselves too.
E2E_DIST=dist node tests/e2e/sequence.e2e.mjs || status=1
# Issue 31's root path as the page gives it (no lurch, no slide back) serves dist/ itself.
E2E_DIST=dist node tests/e2e/motion.e2e.mjs || status=1
# Issue 35's "see inside" view (the bank map, the latent pad, the pipeline) serves dist/ itself.
E2E_DIST=dist node tests/e2e/teach.e2e.mjs || status=1
# Issue 34's model menu (switching models; absent, damaged, unknown ones) serves a copy of dist/ itself.
E2E_DIST=dist node tests/e2e/models.e2e.mjs || status=1
exit "$status"
