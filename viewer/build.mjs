// Bundles the parts of three.js the viewer uses (src/three_entry.js) into one minified script
// that defines the global THREE, for `lidarclust view` to embed in its HTML files.
// Usage: node build.mjs [--out FILE]   (default: vendor/three.bundle.min.js)
// CMake runs it at build time when node_modules/ exists; otherwise the committed
// vendor/three.bundle.min.js is embedded (refresh it with `npm run vendor`).
import { build } from 'esbuild';
import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const outIndex = process.argv.indexOf('--out');
const outfile = outIndex > 0 ? process.argv[outIndex + 1] : join(here, 'vendor', 'three.bundle.min.js');
const version = JSON.parse(readFileSync(join(here, 'node_modules', 'three', 'package.json'))).version;

await build({
  entryPoints: [join(here, 'src', 'three_entry.js')],
  bundle: true,
  minify: true,
  format: 'iife',
  globalName: 'THREE',
  target: 'es2020',
  legalComments: 'none',
  banner: { js: `/* three.js ${version} (MIT licence, (c) 2010-2026 three.js authors: viewer/vendor/LICENSE) */` },
  outfile,
  logLevel: 'warning',
});
