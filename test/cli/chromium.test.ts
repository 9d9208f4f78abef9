import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { BROWSER_FLAGS, findChromium, MissingChromiumError } from '../../src/cli/chromium.ts';

describe('findChromium', () => {
  const dir = mkdtempSync(join(tmpdir(), 'weft-chromium-'));
  const fake = join(dir, 'chromium-browser');
  writeFileSync(fake, '#!/bin/sh\n', { mode: 0o755 });
  const notExec = join(dir, 'plain');
  writeFileSync(notExec, '', { mode: 0o644 });

  it('uses CHROMIUM_PATH first', () => {
    expect(findChromium({ CHROMIUM_PATH: fake, PATH: '' })).toBe(fake);
  });

  it('fails with install instructions when CHROMIUM_PATH is not executable', () => {
    for (const bad of ['/nonexistent', notExec, dir]) {
      expect(() => findChromium({ CHROMIUM_PATH: bad })).toThrow(MissingChromiumError);
      expect(() => findChromium({ CHROMIUM_PATH: bad })).toThrow(/apt-get install -y chromium.*CHROMIUM_PATH=\/path\/to\/chromium/);
    }
  });

  it('treats an empty CHROMIUM_PATH as unset and searches PATH', () => {
    expect(findChromium({ CHROMIUM_PATH: '', PATH: `/nonexistent:${dir}` }, '/nonexistent/chromium')).toBe(fake);
  });

  it('throws MissingChromiumError when nothing is found', () => {
    expect(() => findChromium({ PATH: '/nonexistent' }, '/nonexistent/chromium')).toThrow(
      /none of chromium, chromium-browser, google-chrome is on PATH.*apt-get install -y chromium/,
    );
  });

  it('uses SwiftShader flags', () => {
    expect(BROWSER_FLAGS).toEqual(['--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist']);
  });
});
