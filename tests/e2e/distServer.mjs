// A static server of the built site for the browser checks that serve dist/ themselves
// (share.e2e.mjs, sequence.e2e.mjs, scripts/studio-animation.mjs): on 127.0.0.1, a free port,
// no caching; optionally the same files under a sub-path; 404s are recorded.
import { createServer } from 'node:http';
import { existsSync, readFileSync, statSync } from 'node:fs';
import { extname, join, normalize, sep } from 'node:path';

const TYPES = {
  '.html': 'text/html; charset=utf-8', '.js': 'text/javascript', '.mjs': 'text/javascript', '.css': 'text/css',
  '.json': 'application/json', '.wasm': 'application/wasm', '.onnx': 'application/octet-stream',
  '.bin': 'application/octet-stream', '.glb': 'model/gltf-binary', '.png': 'image/png', '.svg': 'image/svg+xml',
};

/** Serves the folder `dist` (an absolute path) -> { server, origin, notFound: requested URLs answered 404 }. */
export async function serveDist(dist, { subpath = null } = {}) {
  const notFound = [];
  const server = createServer((req, res) => {
    let path = decodeURIComponent(new URL(req.url ?? '/', 'http://x').pathname);
    if (subpath && path.startsWith(subpath)) path = '/' + path.slice(subpath.length);
    if (path.endsWith('/')) path += 'index.html';
    const file = normalize(join(dist, path));
    if (!file.startsWith(dist + sep) || !existsSync(file) || !statSync(file).isFile()) {
      notFound.push(req.url);
      res.writeHead(404).end('not found');
      return;
    }
    res.writeHead(200, { 'content-type': TYPES[extname(file)] ?? 'application/octet-stream', 'cache-control': 'no-store' });
    res.end(readFileSync(file));
  });
  await new Promise((r) => server.listen(0, '127.0.0.1', r));
  return { server, origin: `http://127.0.0.1:${server.address().port}`, notFound };
}

/** Aborts every request of `context` to anything but `origin` (data: and blob: URLs pass) and
 * records it in `offOrigin`: the page must work offline. */
export async function keepToOrigin(context, origin, offOrigin) {
  await context.route('**/*', (route) => {
    const url = route.request().url();
    if (url.startsWith(origin + '/') || url.startsWith('data:') || url.startsWith('blob:')) return route.continue();
    offOrigin.push(url);
    return route.abort('blockedbyclient');
  });
}
