// ctest entry point for `tsc --checkJs --strict` over web/ (exits 77, ctest SKIP, when
// typescript is not installed: run `npm install` in web/).
import { existsSync } from 'node:fs';
import { spawnSync } from 'node:child_process';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const web = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../web');
const tsc = path.join(web, 'node_modules/typescript/bin/tsc');
if (!existsSync(tsc)) {
  console.log('SKIP: typescript missing; run `npm install` in web/');
  process.exit(77);
}
const r = spawnSync(process.execPath, [tsc, '-p', path.join(web, 'jsconfig.json')], { stdio: 'inherit' });
process.exit(r.status ?? 1);
