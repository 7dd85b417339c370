// Builds the browser UI into one folder the server serves: generated schema types, a type check
// (a field renamed in C++'s schema fails here), then esbuild bundles src/main.ts with three.js
// into app.js, and the CSS files the modules import into app.css.
// Usage: node scripts/build.mjs [--outdir DIR] [--no-typecheck]   (default outdir: ../build/web)
import { execFileSync } from 'node:child_process';
import { copyFileSync, mkdirSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import * as esbuild from 'esbuild';
import { generateTypes } from './gen-types.mjs';

const webDir = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const args = process.argv.slice(2);
const flag = (name) => {
  const i = args.indexOf(name);
  return i >= 0 ? args[i + 1] : undefined;
};
const outdir = resolve(flag('--outdir') ?? join(webDir, '..', 'build', 'web'));

if (!args.includes('--no-typecheck')) {
  generateTypes();
  const tsc = join(webDir, 'node_modules', 'typescript', 'bin', 'tsc');
  execFileSync(process.execPath, [tsc, '--noEmit', '-p', webDir], { stdio: 'inherit' });
}
mkdirSync(outdir, { recursive: true });
const result = await esbuild.build({
  entryPoints: [join(webDir, 'src', 'main.ts')],
  bundle: true,
  format: 'esm',
  target: 'es2022',
  minify: true,
  sourcemap: true,
  outfile: join(outdir, 'app.js'),
  metafile: true,
  logLevel: 'warning',
});
copyFileSync(join(webDir, 'src', 'index.html'), join(outdir, 'index.html'));
const bytes = Object.values(result.metafile.outputs).reduce((n, o) => n + o.bytes, 0);
console.log(`web: built ${outdir} (${(bytes / 1024).toFixed(0)} KiB)`);
