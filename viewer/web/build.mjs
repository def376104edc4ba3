// Bundles the replay page into one folder (default ../../build/viewer/web, or --outdir DIR):
// index.html, viewer.js (three.js, uPlot and the page, one classic script so that the page works
// from file://), viewer.css, uPlot.min.css. Everything comes from node_modules (npm ci): no CDN.
import { build } from 'esbuild';
import { copyFileSync, mkdirSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const i = process.argv.indexOf('--outdir');
const outdir = i > 0 ? process.argv[i + 1] : join(here, '..', '..', 'build', 'viewer', 'web');
mkdirSync(outdir, { recursive: true });
await build({
  entryPoints: [join(here, 'src', 'main.js')],
  bundle: true,
  format: 'iife',
  minify: true,
  sourcemap: false,
  target: ['chrome110'],
  outfile: join(outdir, 'viewer.js'),
  logLevel: 'warning',
  legalComments: 'linked',
});
copyFileSync(join(here, 'src', 'index.html'), join(outdir, 'index.html'));
copyFileSync(join(here, 'src', 'viewer.css'), join(outdir, 'viewer.css'));
copyFileSync(join(here, 'node_modules', 'uplot', 'dist', 'uPlot.min.css'), join(outdir, 'uPlot.min.css'));
console.log(`stride-view bundle: ${outdir}`);
