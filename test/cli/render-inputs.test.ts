// `weft render --scene jeans --wash 7` and `--garment` end to end (in process, through main()), and
// the one-line errors for a bad wash map or a garment without uvs, which stop before the browser.
import { mkdtempSync, readFileSync, truncateSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { main, type CliIo } from '../../src/cli/main.ts';
import type { RenderRequest } from '../../src/cli/args.ts';
import { loadRenderInputs } from '../../src/cli/renderInputs.ts';
import { decodePng, imageStats, type RgbaImage } from '../../src/cli/image.ts';
import { encodeWashPng } from '../../src/cli/washFile.ts';
import { gltfQuad } from '../helpers/gltf.ts';

let dir: string;
const QUAD = ['o quad', 'v -0.5 0 0', 'v 0.5 0 0', 'v 0.5 1 0', 'v -0.5 1 0', 'vt 0 0', 'vt 1 0', 'vt 1 1', 'vt 0 1', 'f 1/1 2/2 3/3', 'f 1/1 3/3 4/4'].join('\n');
beforeAll(() => {
  dir = mkdtempSync(join(tmpdir(), 'weft-render-inputs-'));
  writeFileSync(join(dir, 'text.png'), 'not a picture');
  writeFileSync(join(dir, 'quad.obj'), QUAD);
  writeFileSync(join(dir, 'nouv.obj'), QUAD.split('\n').filter((l) => !l.startsWith('vt')).join('\n').replace(/\/\d/g, ''));
  const data = Float32Array.from({ length: 16 * 16 }, (_, i) => (i % 16) / 15);
  writeFileSync(join(dir, 'ramp.png'), encodeWashPng({ width: 16, height: 16, data, bounds: { uMin: 0, uMax: 1, vMin: 0, vMax: 1 } }));
  // A .gltf with its buffer in a file beside it (the name percent-escaped), as Blender exports one.
  const { json, bin } = gltfQuad({ uri: 'quad%20data.bin' });
  writeFileSync(join(dir, 'quad.gltf'), JSON.stringify(json));
  writeFileSync(join(dir, 'quad data.bin'), bin);
  writeFileSync(join(dir, 'missing.gltf'), JSON.stringify(gltfQuad({ uri: 'gone.bin' }).json));
  writeFileSync(join(dir, 'url.gltf'), JSON.stringify(gltfQuad({ uri: 'https://example.com/quad.bin' }).json));
  writeFileSync(join(dir, 'short.gltf'), JSON.stringify(gltfQuad({ uri: 'short.bin' }).json));
  writeFileSync(join(dir, 'short.bin'), bin.slice(0, 40));
});

/** `weft render argv` up to the render, which is not done; `requests` collects what it would have rendered. */
const requests: RenderRequest[] = [];
async function weft(...argv: string[]): Promise<{ code: number; stderr: string; rendered: boolean }> {
  let stderr = '';
  const io: CliIo = { stdout: () => undefined, stderr: (t) => void (stderr += t) };
  let rendered = false;
  const code = await main(['render', ...argv], io, async (request) => {
    rendered = true;
    requests.push(request);
  });
  return { code, stderr, rendered };
}

async function render(...argv: string[]): Promise<{ stderr: string; image: RgbaImage }> {
  let stderr = '';
  const io: CliIo = { stdout: () => undefined, stderr: (t) => void (stderr += t) };
  const out = join(dir, `${argv.join('_').replace(/[^a-z0-9]+/gi, '-')}.png`);
  const code = await main(['render', ...argv, '--ssaa', '1', '--out', out], io);
  expect(stderr).not.toMatch(/warning|NaN|error/);
  expect(code).toBe(0);
  return { stderr, image: decodePng(readFileSync(out)) };
}

/** Mean sRGB luma of the pixels that are not the background (0x2a2a2a). */
function fabricLuma(img: RgbaImage): { luma: number; share: number } {
  let sum = 0;
  let n = 0;
  for (let i = 0; i < img.data.length; i += 4) {
    const [r, g, b] = [img.data[i], img.data[i + 1], img.data[i + 2]];
    if (Math.abs(r - 0x2a) + Math.abs(g - 0x2a) + Math.abs(b - 0x2a) <= 3) continue;
    sum += 0.2126 * r + 0.7152 * g + 0.0722 * b;
    n++;
  }
  return { luma: sum / Math.max(n, 1), share: n / (img.width * img.height) };
}

describe('weft render --wash / --garment', () => {
  it('reads a .gltf whose buffers are files beside it, and names the buffer and the file when one cannot be read', async () => {
    expect(await weft('--garment', join(dir, 'quad.gltf'))).toEqual({ code: 0, rendered: true, stderr: '' });
    const file = (name: string) => join(dir, name);
    expect(await weft('--garment', file('missing.gltf'))).toEqual({
      code: 2,
      rendered: false,
      stderr: `weft render: bad garment: ${file('missing.gltf')}: cannot read buffer 0's file "gone.bin": no such file ${file('gone.bin')}\n`,
    });
    expect(await weft('--garment', file('url.gltf'))).toEqual({
      code: 2,
      rendered: false,
      stderr: `weft render: bad garment: ${file('url.gltf')}: buffer 0 is a URL ("https://example.com/quad.bin"); only files beside the .gltf, or data: URIs, can be read\n`,
    });
    expect(await weft('--garment', file('short.gltf'))).toEqual({
      code: 2,
      rendered: false,
      stderr: `weft render: bad garment: ${file('short.gltf')}: buffer 0's file "short.bin" has 40 bytes, the glTF says 92\n`,
    });
  });

  it('exits 2 with one line for a bad wash map or a garment without uvs, before starting a browser', async () => {
    const bad = await weft('--scene', 'jeans', '--wash', join(dir, 'text.png'));
    expect(bad).toEqual({ code: 2, rendered: false, stderr: 'weft render: bad wash map: text.png is not a PNG or JPEG image: it starts with 6e 6f 74 20 61 20 70 69 "not a pi"\n' });
    const nouv = await weft('--garment', join(dir, 'nouv.obj'));
    expect(nouv).toEqual({ code: 2, rendered: false, stderr: `weft render: bad garment: ${join(dir, 'nouv.obj')} has no texture coordinates (vt); Weft needs uvs along the warp\n` });
    const strength = await weft('--wash', '7', '--wash-strength', '1.5');
    expect(strength).toEqual({ code: 2, rendered: false, stderr: 'weft render: --wash-strength must be a number from 0 to 1, got "1.5"\n' });
    const unknown = await weft('--wash-map', 'x.png');
    expect(unknown.code).toBe(2);
    expect(unknown.stderr).toMatch(/^weft render: unknown option '--wash-map' \(see weft render --help\)\n$/);
  });

  it('renders the jeans with --wash 7: not blank, no NaN, lighter than without the wash', async () => {
    const size = ['--scene', 'jeans', '--distance', 'mid', '--width', '48', '--height', '64'];
    const plain = await render(...size);
    const washed = await render(...size, '--wash', '7');
    expect(washed.stderr).toMatch(/rendering denim on jeans \(mid, analytic\) at 48x64/);
    for (const { image } of [plain, washed]) {
      expect([image.width, image.height]).toEqual([48, 64]);
      expect(imageStats(image).stddev).toBeGreaterThan(5);
    }
    const [a, b] = [fabricLuma(plain.image), fabricLuma(washed.image)];
    expect(a.share).toBeGreaterThan(0.3);
    expect(b.luma).toBeGreaterThan(a.luma * 1.1);
  });

  it('renders a --garment (OBJ) with a wash map file over its uv range, framed on it', async () => {
    const { stderr, image } = await render('--garment', join(dir, 'quad.obj'), '--wash', join(dir, 'ramp.png'), '--width', '48', '--height', '48');
    expect(stderr).toMatch(/rendering denim on .*quad\.obj \(far, analytic\)/);
    const { share } = fabricLuma(image);
    expect(share).toBeGreaterThan(0.2);
    expect(share).toBeLessThan(0.95);
  });
});

/** A 0.5 x 1.2 x 0.3 m tube, tall along z (a z-up simulation export), with uvs, as OBJ text. */
function zUpTube(): string {
  const ring = [[0, 0], [0.5, 0], [0.5, 0.3], [0, 0.3], [0, 0]];
  const lines = ring.flatMap(([x, y], k) => [`v ${x} ${y} 0`, `v ${x} ${y} 1.2`, `vt ${k} 0`, `vt ${k} 1.2`]);
  for (let i = 0; i < 4; i++) lines.push(`f ${[2 * i + 1, 2 * i + 3, 2 * i + 4, 2 * i + 2].map((k) => `${k}/${k}`).join(' ')}`);
  return `${lines.join('\n')}\n`;
}

describe('weft render --garment: limits, repairs and guesses', () => {
  it('says in one line why a garment file gone since the options were checked cannot be read', async () => {
    const path = join(dir, 'gone.obj');
    expect(await loadRenderInputs({ garment: { file: 'gone.obj', path } }, 'jeans')).toEqual({ ok: false, error: `cannot read garment file "gone.obj": no such file ${path}` });
  });

  it('refuses a file over the byte limit from its size, before reading it', async () => {
    const huge = join(dir, 'huge.obj');
    writeFileSync(huge, '');
    truncateSync(huge, 129 * 1024 * 1024); // sparse: no 129 MiB written
    expect(await weft('--garment', huge)).toEqual({
      code: 2,
      rendered: false,
      stderr: `weft render: garment file "${huge}" is 129 MiB, over the limit of 128 MiB; decimate it (e.g. Blender's Decimate modifier) or split it\n`,
    });
    // A .gltf's buffer files count with it, each checked before it is read.
    const gltf = join(dir, 'big.gltf');
    writeFileSync(gltf, JSON.stringify(gltfQuad({ uri: 'big.bin' }).json));
    writeFileSync(join(dir, 'big.bin'), '');
    truncateSync(join(dir, 'big.bin'), 128 * 1024 * 1024);
    const r = await weft('--garment', gltf);
    expect(r.code).toBe(2);
    expect(r.stderr).toMatch(/^weft render: bad garment: .*big\.gltf: cannot read buffer 0's file "big\.bin": garment file ".*big\.gltf" with its buffers is 134,218,\d{3} bytes, over the limit of 128 MiB\n$/);
  });

  it('renders a file cut mid-line with a warning saying what was dropped, and refuses a face past the vertices, naming the line', async () => {
    const cut = join(dir, 'cut.obj');
    writeFileSync(cut, `${QUAD}\nf 1/1 2/`);
    const r = await weft('--garment', cut);
    expect(r).toEqual({ code: 0, rendered: true, stderr: '' });
    expect(requests.at(-1)!.warnings).toEqual([`${cut}: the file ends mid-line at line 12 (truncated?); dropped the incomplete statement "f 1/1 2/"`]);
    const corrupt = join(dir, 'corrupt.obj');
    writeFileSync(corrupt, `${QUAD}\nf 1/1 2/2 9/9\n`);
    expect(await weft('--garment', corrupt)).toEqual({
      code: 2,
      rendered: false,
      stderr: `weft render: bad garment: ${corrupt}: line 12: face corner "9/9" refers to vertex 9, but only 4 vertices are defined before it (the file is cut short or corrupt)\n`,
    });
  });

  it('warns of a guessed z-up, which --up overrides; both reach the request for the page', async () => {
    const tube = join(dir, 'tube.obj');
    writeFileSync(tube, zUpTube());
    expect((await weft('--garment', tube)).code).toBe(0);
    const guessed = requests.at(-1)!;
    expect(guessed.warnings).toEqual([`${tube}: guessed it is z-up: it is 1.20 tall in z and 0.300 in y, and no exporter comment says y-up; turned it y-up; --up y|z overrides`]);
    expect([guessed.garment!.up, guessed.garment!.units]).toEqual(['z', 'm']);
    expect((await weft('--garment', tube, '--up', 'y', '--units', 'cm')).code).toBe(0);
    const told = requests.at(-1)!;
    expect(told.warnings).toBeUndefined();
    expect([told.garment!.up, told.garment!.units]).toEqual(['y', 'cm']);
  });

  it('checks --up and --units', async () => {
    const quad = join(dir, 'quad.obj');
    expect(await weft('--garment', quad, '--up', 'x')).toEqual({ code: 2, rendered: false, stderr: 'weft render: --up must be one of y, z, got "x"\n' });
    expect(await weft('--garment', quad, '--units', 'ft')).toEqual({ code: 2, rendered: false, stderr: 'weft render: --units must be one of m, cm, mm, in, got "ft"\n' });
    expect(await weft('--units', 'cm')).toEqual({ code: 2, rendered: false, stderr: 'weft render: --units needs --garment\n' });
  });
});
