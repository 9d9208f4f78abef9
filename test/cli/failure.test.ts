// `weft render` ends cleanly whatever happens to its page or browser: a crashed page, a killed
// browser, a render past --timeout, SIGINT and SIGTERM each end the CLI within seconds, with its
// exit code, one message saying what happened and what to try, no stack trace, and no Chromium
// process left behind. The faults come from the CLI's WEFT_TEST_FAULT hook (src/cli/main.ts), which
// makes the page crash (as a renderer out of memory does), hang (as a stuck shader does) or the
// browser die mid-render.
import { spawn, spawnSync } from 'node:child_process';
import { mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';

const ROOT = fileURLToPath(new URL('../../', import.meta.url));
const BIN = join(ROOT, 'bin', 'weft.mjs');

interface Run {
  code: number | null;
  stderr: string;
  stdout: string;
  /** Milliseconds from the fault (or the signal) to the exit. */
  endMs: number;
  /** Command lines of processes still running that were started under this run's TMPDIR. */
  leftovers: string[];
}

/** Processes whose command line names `dir` (Playwright puts Chromium's profile under TMPDIR). */
function processesUnder(dir: string): string[] {
  const r = spawnSync('pgrep', ['-af', dir], { encoding: 'utf8' });
  return r.stdout.split('\n').filter((l) => l.trim() !== '' && !l.includes('pgrep'));
}

/**
 * Runs `weft render` (small, one sample) with WEFT_TEST_FAULT=`fault`, its own TMPDIR, and
 * `signal` sent once the render has begun; `endMs` counts from the moment the render begins.
 */
function renderWithFault(fault: string, extra: string[] = [], signal?: NodeJS.Signals): Promise<Run> {
  const tmp = mkdtempSync(join(tmpdir(), 'weft-failure-'));
  return new Promise((resolve, reject) => {
    const args = [BIN, 'render', '--width', '32', '--height', '32', '--ssaa', '1', '--out', join(tmp, 'out.png'), ...extra];
    const child = spawn(process.execPath, args, { cwd: ROOT, env: { ...process.env, TMPDIR: tmp, WEFT_TEST_FAULT: fault } });
    let stdout = '';
    let stderr = '';
    let renderingAt = 0;
    child.stdout.on('data', (d: Buffer) => (stdout += d.toString()));
    child.stderr.on('data', (d: Buffer) => {
      stderr += d.toString();
      if (!renderingAt && /rendering denim/.test(stderr)) {
        renderingAt = Date.now();
        if (signal) setTimeout(() => child.kill(signal), 500);
      }
    });
    child.on('error', reject);
    child.on('close', async (code) => {
      const endMs = Date.now() - renderingAt;
      // Give the kernel a moment to reap what the CLI killed on its way out.
      let leftovers = processesUnder(tmp);
      for (let k = 0; k < 20 && leftovers.length > 0; k++) {
        await new Promise((r) => setTimeout(r, 100));
        leftovers = processesUnder(tmp);
      }
      resolve({ code, stderr, stdout, endMs, leftovers });
    });
  });
}

/** The lines after the render began: what the user is told about the failure. */
function failureLines(r: Run): string[] {
  const lines = r.stderr.split('\n').filter((l) => l !== '');
  return lines.slice(lines.findIndex((l) => l.startsWith('rendering denim')) + 1);
}

describe('weft render ends cleanly when the page or the browser fails', () => {
  // Five CLIs at once: each spends most of its time starting, so together they take little
  // longer than one.
  const runs = Promise.all([
    renderWithFault('page-crash'),
    renderWithFault('browser-exit'),
    renderWithFault('page-hang', ['--timeout', '6']),
    renderWithFault('page-hang', ['--timeout', '120'], 'SIGINT'),
    renderWithFault('page-hang', ['--timeout', '120'], 'SIGTERM'),
  ]);

  it('a crashed page: exit 1 within seconds, one line naming the crash and what to try, no process left', async () => {
    const [crash] = await runs;
    expect(crash.code).toBe(1);
    expect(failureLines(crash)).toEqual([
      'weft render: the render page crashed (Chromium ran out of memory, or its GPU process failed), rendering denim at 32x32; try a lower --ssaa or a smaller --width/--height; --verbose shows the page\'s log',
    ]);
    expect(crash.stderr).not.toMatch(/\n\s+at /); // no stack trace
    expect(crash.endMs).toBeLessThan(15_000);
    expect(crash.leftovers).toEqual([]);
  });

  it('a browser that dies mid-render: exit 1, one line saying it exited, no process left', async () => {
    const [, exited] = await runs;
    expect(exited.code).toBe(1);
    const lines = failureLines(exited);
    expect(lines).toHaveLength(1);
    expect(lines[0]).toMatch(/^weft render: the browser exited before the render finished \(it was killed, or it crashed\), rendering denim at 32x32; run it again/);
    expect(exited.stderr).not.toMatch(/\n\s+at /);
    expect(exited.endMs).toBeLessThan(15_000);
    expect(exited.leftovers).toEqual([]);
  });

  it('a stuck render: --timeout ends it with exit 1, naming the timeout and what to try, no process left', async () => {
    const [, , hung] = await runs;
    expect(hung.code).toBe(1);
    const lines = failureLines(hung);
    expect(lines).toHaveLength(1);
    expect(lines[0]).toMatch(/^weft render: the render did not finish within 6 s, rendering denim at 32x32; raise --timeout \(now 6 s\)/);
    // The timeout counts from the render's start; the close after it takes seconds, even with the page stuck.
    expect(hung.endMs).toBeLessThan(6_000 + 10_000);
    expect(hung.leftovers).toEqual([]);
  });

  it('SIGINT (Ctrl-C) and SIGTERM: the browser is closed and the CLI exits with the signal\'s code', async () => {
    const [, , , interrupted, terminated] = await runs;
    expect(interrupted.code).toBe(130);
    expect(failureLines(interrupted)).toEqual(['weft render: stopped by SIGINT; closing the browser']);
    expect(interrupted.endMs).toBeLessThan(500 + 8_000);
    expect(interrupted.leftovers).toEqual([]);
    expect(terminated.code).toBe(143);
    expect(failureLines(terminated)).toEqual(['weft render: stopped by SIGTERM; closing the browser']);
    expect(terminated.leftovers).toEqual([]);
  });
});
