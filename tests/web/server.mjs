// A loopback HTTP server for the browser test: GET and HEAD of regular files
// under a fixed table of URL prefixes -> folders, nothing else (no '..', no
// encoded separators, no symlinks out of a folder, no listing).
import { createServer } from 'node:http';
import { realpathSync, statSync, createReadStream } from 'node:fs';
import { extname, join, sep } from 'node:path';

const TYPES = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.json': 'application/json',
  '.glb': 'model/gltf-binary',
  '.png': 'image/png',
};

// The file `urlPath` names under `routes` ({'/web/': '/abs/dir', ...}), or null.
export function resolvePath(routes, urlPath) {
  let path;
  try {
    path = decodeURIComponent(urlPath);
  } catch {
    return null;
  }
  if (path.includes('\0') || path.includes('\\')) return null;
  for (const [prefix, folder] of Object.entries(routes)) {
    if (!path.startsWith(prefix)) continue;
    const rest = path.slice(prefix.length);
    if (rest.split('/').some((part) => part === '..' || part === '.' || part === '')) return null;
    const root = realpathSync(folder);
    let file;
    try {
      file = realpathSync(join(root, rest));
    } catch {
      return null;
    }
    if (!file.startsWith(root + sep) || !statSync(file).isFile() || !(extname(file) in TYPES)) return null;
    return file;
  }
  return null;
}

// Starts serving `routes` on 127.0.0.1 (a free port); resolves to {url, close}.
export function startServer(routes) {
  const server = createServer((request, response) => {
    const file = request.method === 'GET' || request.method === 'HEAD' ? resolvePath(routes, new URL(request.url, 'http://x').pathname) : null;
    if (!file) {
      response.writeHead(request.method === 'GET' || request.method === 'HEAD' ? 404 : 405).end();
      return;
    }
    response.writeHead(200, { 'content-type': TYPES[extname(file)], 'cache-control': 'no-store' });
    if (request.method === 'HEAD') response.end();
    else createReadStream(file).pipe(response);
  });
  return new Promise((resolve, reject) => {
    server.on('error', reject);
    server.listen(0, '127.0.0.1', () => {
      const { port } = server.address();
      resolve({ url: `http://127.0.0.1:${port}`, close: () => new Promise((done) => server.close(done)) });
    });
  });
}
