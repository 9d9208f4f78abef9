// `import { evaluateFabric, presets, validateParams } from 'weft/model'` works for any script in
// the clone after `npm ci` (the package exports its compiled reference as weft/model).
import { execFileSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { evaluateFabric, presets } from '../../src/model/index.ts';

describe('weft/model package export', () => {
  it('is importable by plain Node and computes the same values as the source', () => {
    const root = fileURLToPath(new URL('../../', import.meta.url));
    const script = `import { evaluateFabric, presets, validateParams } from 'weft/model';
      const q = { uv: [0.123, 0.456], wi: [0.3, 0.2, 0.932], wo: [-0.2, 0.1, 0.97] };
      console.log(JSON.stringify({ ok: validateParams(presets.denim).ok, v: evaluateFabric(presets.denim, q) }));`;
    const out = execFileSync(process.execPath, ['--input-type=module', '-e', script], { cwd: root, encoding: 'utf8' });
    const r = JSON.parse(out) as { ok: boolean; v: number[] };
    expect(r.ok).toBe(true);
    expect(r.v).toEqual(evaluateFabric(presets.denim, { uv: [0.123, 0.456], wi: [0.3, 0.2, 0.932], wo: [-0.2, 0.1, 0.97] }));
  });
});
