// `weft wif info | drawdown | export` in process, through main(): the summary as text and JSON of a
// hand-written draft with warnings, its drawdown, an exported preset read back, and the one-line
// errors (exit 2) of a broken or missing file; then one small real `weft render --wif`.
import { existsSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { decodePng, imageStats } from '../../src/cli/image.ts';
import { main, type CliIo } from '../../src/cli/main.ts';
import { DRAWDOWN_CELL_PX, type WifInfo } from '../../src/cli/wif.ts';
import { presetDensities, presets } from '../../src/model/presets.ts';

/**
 * A 2/2 twill over 8 ends and 4 picks as a person might write it: inches, a 0..999 palette, four
 * red and four white ends, a blue weft. No Rising Shed, and [CONTENTS] forgets [TEXT] and
 * [WARP COLORS]: two warnings.
 */
const HAND = `; hand-written 2/2 twill
[WIF]
Version=1.1
Date=April 20, 1997
Developers=weaver@example.com
Source Program=Notepad

[CONTENTS]
WEAVING=true
WARP=true
WEFT=true
THREADING=true
TIEUP=true
TREADLING=true
COLOR PALETTE=true
COLOR TABLE=true

[TEXT]
Title=Hand twill

[WEAVING]
Shafts=4
Treadles=4

[WARP]
Threads=8
Units=Inches
Spacing=0.02 ; 50 EPI
Color=1

[WEFT]
Threads=4
Units=Inches
Spacing=0.025
Color=2

[COLOR PALETTE]
Entries=3
Range=0,999

[COLOR TABLE]
1=999,0,0
2=0,0,999
3=999,999,999

[WARP COLORS]
5=3
6=3
7=3
8=3

[THREADING]
1=1
2=2
3=3
4=4
5=1
6=2
7=3
8=4

[TIEUP]
1=1,2
2=2,3
3=3,4
4=4,1

[TREADLING]
1=1
2=2
3=3
4=4
`;

/** The 1-based line of the first line of `text` that starts with `start`. */
function lineOf(text: string, start: string): number {
  return text.split('\n').findIndex((l) => l.startsWith(start)) + 1;
}

const BROKEN = HAND.replace('7=3\n8=4', '7=three\n8=4'); // in [THREADING]

let dir: string;
const file = (name: string) => join(dir, name);
beforeAll(() => {
  dir = mkdtempSync(join(tmpdir(), 'weft-wif-'));
  writeFileSync(file('hand.wif'), HAND);
  writeFileSync(file('broken.wif'), BROKEN);
});

async function weft(...argv: string[]): Promise<{ code: number; stdout: string; stderr: string }> {
  let stdout = '';
  let stderr = '';
  const io: CliIo = { stdout: (t) => void (stdout += t), stderr: (t) => void (stderr += t) };
  const code = await main(argv, io, async () => {
    throw new Error('no render in these tests');
  });
  return { code, stdout, stderr };
}

describe('weft wif info', () => {
  it('prints what the draft holds and every warning', async () => {
    const r = await weft('wif', 'info', file('hand.wif'));
    expect(r.code).toBe(0);
    expect(r.stderr).toBe('');
    const lines = r.stdout.split('\n');
    expect(lines.slice(0, 13)).toEqual([
      `file:      ${file('hand.wif')}`,
      'name:      Hand twill',
      'program:   Notepad',
      'ends:      8',
      'picks:     4',
      'shafts:    4',
      'treadles:  4',
      'shed:      rising',
      'drawdown:  from treadling, repeats every 4 ends x 4 picks',
      'colours:   3 (warp repeats every 8 ends, weft every 1 pick)',
      'units:     inches',
      'density:   19.7 x 15.7 ends x picks per cm (50 x 40 EPI x PPI)',
      'problems:  2',
    ]);
    const problems = lines.slice(13).filter((l) => l !== '');
    expect(problems).toHaveLength(2);
    for (const p of problems) expect(p).toMatch(/^ {2}warning line \d+ \[[A-Z ]+\]: /);
    expect(r.stdout).toMatch(/^ {2}warning line \d+ \[WEAVING\]: no Rising Shed/m);
    expect(r.stdout).toMatch(/\[CONTENTS\] does not list .*TEXT.*WARP COLORS/);
  });

  it('prints the same as JSON with --json', async () => {
    const r = await weft('wif', 'info', file('hand.wif'), '--json');
    expect(r.code).toBe(0);
    const info = JSON.parse(r.stdout) as WifInfo;
    expect(info).toMatchObject({
      file: file('hand.wif'), name: 'Hand twill', sourceProgram: 'Notepad', ends: 8, picks: 4, shafts: 4, treadles: 4,
      shed: 'rising', from: 'treadling', repeat: { ends: 4, picks: 4 }, colours: 3, warpColourRepeat: 8, weftColourRepeat: 1, units: 'inches',
    });
    expect(info.density!.endsPerCm).toBeCloseTo(50 / 2.54, 9);
    expect(info.density!.picksPerCm).toBeCloseTo(40 / 2.54, 9);
    expect(info.problems).toHaveLength(2);
    expect(info.problems.every((p) => p.severity === 'warning' && typeof p.line === 'number' && p.message.length > 0)).toBe(true);
  });

  it('exits 2 with one line naming the file and the line of a broken draft', async () => {
    const r = await weft('wif', 'info', file('broken.wif'));
    expect(r.code).toBe(2);
    expect(r.stdout).toBe('');
    expect(r.stderr).toMatch(new RegExp(`^weft wif: ${file('broken.wif')}:${lineOf(BROKEN, '7=three')}: \\[THREADING\\] [^\\n]*'three'[^\\n]*\\n$`));
    const d = await weft('wif', 'drawdown', file('broken.wif'));
    expect([d.code, d.stderr]).toEqual([2, r.stderr]);
  });

  it('exits 2 with one line for a missing file, a directory, or no file', async () => {
    expect(await weft('wif', 'info', file('gone.wif'))).toEqual({ code: 2, stdout: '', stderr: `weft wif: ${file('gone.wif')}: no such file\n` });
    expect(await weft('wif', 'drawdown', dir)).toEqual({ code: 2, stdout: '', stderr: `weft wif: ${dir}: is a directory\n` });
    const none = await weft('wif', 'info');
    expect(none.code).toBe(2);
    expect(none.stderr).toMatch(/^weft wif: missing required argument 'file' \(see weft wif --help\)\n$/);
  });

  it('exits 2 for a file over the 16 MiB limit, before reading it, in info and in render', async () => {
    const big = file('big.wif');
    writeFileSync(big, HAND + ' '.repeat(17 * 1024 * 1024));
    expect(await weft('wif', 'info', big)).toEqual({ code: 2, stdout: '', stderr: `weft wif: ${big} is 17 MiB, over the limit of 16 MiB\n` });
    expect(await weft('render', '--wif', big)).toEqual({ code: 2, stdout: '', stderr: `weft render: WIF file "${big}" is 17 MiB, over the limit of 16 MiB\n` });
  });
});

describe('weft wif drawdown', () => {
  it('prints rows of 1 and 0, pick 1 first, end 1 leftmost; --repeat only the repeat', async () => {
    expect(await weft('wif', 'drawdown', file('hand.wif'))).toEqual({ code: 0, stderr: '', stdout: '11001100\n01100110\n00110011\n10011001\n' });
    expect((await weft('wif', 'drawdown', file('hand.wif'), '--repeat')).stdout).toBe('1100\n0110\n0011\n1001\n');
  });

  it('--png draws it in the colours of the threads on top, a square a crossing', async () => {
    const out = file('gingham-drawdown.png');
    expect(await weft('wif', 'export', '--preset', 'gingham', '--out', file('g.wif'))).toMatchObject({ code: 0 });
    expect(await weft('wif', 'drawdown', file('g.wif'), '--png', out)).toEqual({ code: 0, stdout: '', stderr: `wrote ${out}\n` });
    const img = decodePng(readFileSync(out));
    expect([img.width, img.height]).toEqual([24 * DRAWDOWN_CELL_PX, 24 * DRAWDOWN_CELL_PX]);
    const at = (i: number, j: number) => [...img.data.subarray(((j * DRAWDOWN_CELL_PX + 2) * img.width + i * DRAWDOWN_CELL_PX + 2) * 4, ((j * DRAWDOWN_CELL_PX + 2) * img.width + i * DRAWDOWN_CELL_PX + 2) * 4 + 3)];
    const red = [0xb3, 0x20, 0x2c];
    const white = [0xf1, 0xed, 0xe4];
    // Plain weave: end 1 is up at pick 1. Ends and picks 1-12 are red, 13-24 white.
    expect(at(0, 0)).toEqual(red); // warp end 1 on top
    expect(at(13, 0)).toEqual(red); // weft pick 1 on top (end 14 is down)
    expect(at(12, 0)).toEqual(white); // warp end 13 on top
    expect(at(1, 12)).toEqual(white); // weft pick 13 on top
    expect((await weft('wif', 'drawdown', file('g.wif'), '--png', join(dir, 'no', 'such', 'x.png'))).code).toBe(2);
  });
});

describe('weft wif export', () => {
  it('writes a preset with its colours and real density, which info reads back', async () => {
    const out = file('gingham.wif');
    const w = await weft('wif', 'export', '--preset', 'gingham', '--out', out);
    expect(w).toEqual({ code: 0, stdout: '', stderr: `wrote ${out}\n` });
    expect((await weft('wif', 'export', '--preset', 'gingham')).stdout).toBe(readFileSync(out, 'utf8'));
    const info = JSON.parse((await weft('wif', 'info', out, '--json')).stdout) as WifInfo;
    expect(info).toMatchObject({ name: 'Gingham (yarn-dyed plain weave)', ends: 24, picks: 24, shafts: 2, treadles: 2, repeat: { ends: 2, picks: 2 }, colours: 2, warpColourRepeat: 24, weftColourRepeat: 24, units: 'centimeters', problems: [] });
    expect(info.sourceProgram).toMatch(/^Weft \d+\.\d+\.\d+/);
    expect(info.density!.endsPerCm).toBeCloseTo(presetDensities.gingham.endsPerCm, 9);
    expect(info.density!.picksPerCm).toBeCloseTo(presetDensities.gingham.picksPerCm, 9);
    expect((await weft('wif', 'drawdown', out, '--repeat')).stdout).toBe(presets.gingham.pattern.rows.map((r) => r.join('')).join('\n') + '\n');
  });

  it('accepts a kebab-case name and refuses an unknown preset or an unwritable file in one line', async () => {
    expect((await weft('wif', 'export', '--preset', 'red-twill')).stdout).toMatch(/^Title=2\/2 twill, red/m);
    const bad = await weft('wif', 'export', '--preset', 'tweed');
    expect(bad.code).toBe(2);
    expect(bad.stderr).toMatch(/^weft wif: unknown preset "tweed"; choose one of plain, [^\n]*\n$/);
    const nowhere = await weft('wif', 'export', '--preset', 'plain', '--out', file('no/such/dir.wif'));
    expect(nowhere).toEqual({ code: 2, stdout: '', stderr: `weft wif: ${file('no/such/dir.wif')}: cannot write the file (ENOENT)\n` });
  });
});

describe('weft render --wif', () => {
  it('renders a draft at its own density, saying so, to a PNG that is not blank', async () => {
    const out = file('hand-drape.png');
    let stderr = '';
    const io: CliIo = { stdout: () => undefined, stderr: (t) => void (stderr += t) };
    const code = await main(['render', '--wif', file('hand.wif'), '--width', '64', '--height', '48', '--ssaa', '1', '--out', out], io);
    expect(stderr).not.toMatch(/NaN|error/);
    expect(code).toBe(0);
    expect(stderr).toContain(`rendering ${file('hand.wif')} (plain yarns) on drape (far, analytic) at 64x48`);
    expect(stderr).toMatch(/^weft render: density 19\.7 x 15\.7 ends x picks per cm \(50 x 40 EPI x PPI\), from .*hand\.wif's thread spacing; on drape, 160 cm a uv unit: 3150 x 2520 threads per uv unit$/m);
    expect(stderr).toMatch(/^weft render: warning: .*hand\.wif:\d+: no Rising Shed/m);
    expect(existsSync(out)).toBe(true);
    const img = decodePng(readFileSync(out));
    expect([img.width, img.height]).toEqual([64, 48]);
    const stats = imageStats(img);
    expect(stats.stddev).toBeGreaterThan(5);
    expect(stats.nonBackgroundShare()).toBeGreaterThan(0.2);
  });
});

describe('weft render --wif, bad input', () => {
  it('exits 2 before rendering with one line naming the file and the line', async () => {
    let stderr = '';
    let rendered = false;
    const io: CliIo = { stdout: () => undefined, stderr: (t) => void (stderr += t) };
    const code = await main(['render', '--wif', file('broken.wif')], io, async () => void (rendered = true));
    expect([code, rendered]).toEqual([2, false]);
    expect(stderr).toMatch(new RegExp(`^weft render: ${file('broken.wif')}:${lineOf(BROKEN, '7=three')}: \\[THREADING\\] [^\\n]*\\n$`));
  });
});
