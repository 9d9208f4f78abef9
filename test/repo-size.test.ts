// The tree's size: a device run (a GPU machine for bench/gpu/, which has no network) carries the
// working tree and the paths it names, 64 MiB in all. bench/gpu/prepare.sh's carry (the export,
// compressed, and the wheels) takes about 4 MiB, so the tracked files must leave room for it.
import { execFileSync } from 'node:child_process';
import { existsSync, statSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';

const root = fileURLToPath(new URL('..', import.meta.url));
const MIB = 2 ** 20;
/** 64 MiB a device run, less bench/gpu's carry (about 4 MiB), shared/ and room to grow. */
const TREE_BUDGET_MIB = 48;

function trackedFiles(): string[] | null {
  try {
    return execFileSync('git', ['ls-files', '-z'], { cwd: root, encoding: 'utf8' }).split('\0').filter(Boolean);
  } catch {
    return null;
  }
}

const files = trackedFiles();

describe('the repository', () => {
  it.skipIf(files === null)(`keeps its tracked files under ${TREE_BUDGET_MIB} MiB, so a device run can carry bench/gpu's export beside them`, () => {
    const sizes = files!.filter((f) => existsSync(join(root, f))).map((f) => ({ f, bytes: statSync(join(root, f)).size }));
    const total = sizes.reduce((n, s) => n + s.bytes, 0);
    const largest = [...sizes].sort((a, b) => b.bytes - a.bytes).slice(0, 5).map((s) => `${s.f} ${(s.bytes / MIB).toFixed(1)} MiB`);
    expect(total / MIB, `tracked files ${(total / MIB).toFixed(1)} MiB; largest: ${largest.join(', ')}`).toBeLessThan(TREE_BUDGET_MIB);
  });
});
