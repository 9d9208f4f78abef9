import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { isArgsError, parseRenderArgs, type RenderRequest } from '../../src/cli/args.ts';
import { presetNames, presets } from '../../src/model/presets.ts';
import { parameterSpecs } from '../../src/model/params.ts';

let dir: string;
beforeAll(() => {
  dir = mkdtempSync(join(tmpdir(), 'weft-args-'));
  writeFileSync(join(dir, 'good.json'), '{ "threadsPerUnitU": 40 }');
  writeFileSync(join(dir, 'bad.json'), '{ "threadsPerUnitU": 40, }');
  writeFileSync(join(dir, 'wrong.json'), '{ "threadsPerUnitU": 0, "warpDiffuse": "blue", "sheen": 1 }');
  writeFileSync(join(dir, 'list.json'), '[1, 2]');
});

const parse = (...argv: string[]) => parseRenderArgs(argv, { cwd: dir });

describe('parseRenderArgs', () => {
  it('fills in the defaults', () => {
    const r = parse() as RenderRequest;
    expect(isArgsError(r)).toBe(false);
    expect(r).toEqual({
      preset: 'denim',
      scene: 'drape',
      width: 1280,
      height: 720,
      out: 'denim-drape.png',
      outPath: join(dir, 'denim-drape.png'),
      distance: 'far',
      ssaa: 3,
      aa: 'analytic',
      debug: 'none',
      fabric: presets.denim,
    });
  });

  it('accepts good input', () => {
    const r = parse(
      '--preset', 'red-twill', '--scene', 'sphere', '--width', '640', '--height', '16',
      '--distance', 'near', '--params', 'good.json', '--out', 'shot.png',
    ) as RenderRequest;
    expect(r).toEqual({
      preset: 'red-twill',
      scene: 'sphere',
      width: 640,
      height: 16,
      out: 'shot.png',
      outPath: join(dir, 'shot.png'),
      distance: 'near',
      params: { threadsPerUnitU: 40 },
      paramsPath: join(dir, 'good.json'),
      ssaa: 3,
      aa: 'analytic',
      debug: 'none',
      fabric: { ...presets.redTwill, threadsPerUnitU: 40 },
    });
    expect((parse('--width', '8192', '--height', '8192', '--ssaa', '1') as RenderRequest).width).toBe(8192);
  });

  it('rejects an unknown scene', () => {
    expect(parse('--scene', 'cube')).toEqual({ error: 'weft render: unknown scene "cube"; choose one of drape, sphere, plane' });
  });

  it('rejects an unknown distance', () => {
    expect(parse('--distance', 'close')).toEqual({ error: 'weft render: unknown distance "close"; choose one of near, mid, far' });
  });

  it.each(['12.5', '15', '8193', '0', '-64', 'abc', '1e3', '', ' 64'])('rejects width "%s"', (w) => {
    expect(parse('--width', w)).toEqual({ error: `weft render: --width must be an integer from 16 to 8192, got "${w}"` });
  });

  it('rejects a bad height', () => {
    expect(parse('--height', '9000')).toEqual({ error: 'weft render: --height must be an integer from 16 to 8192, got "9000"' });
  });

  it('rejects a missing params file', () => {
    expect(parse('--params', 'nope.json')).toEqual({ error: 'weft render: params file "nope.json" does not exist' });
  });

  it('rejects a params file that is not valid JSON, with the parse error', () => {
    const r = parse('--params', 'bad.json');
    expect(isArgsError(r)).toBe(true);
    const { error } = r as { error: string };
    expect(error.startsWith('weft render: params file "bad.json" is not valid JSON: ')).toBe(true);
    let parseMessage = '';
    try {
      JSON.parse('{ "threadsPerUnitU": 40, }');
    } catch (e) {
      parseMessage = (e as Error).message;
    }
    expect(error).toBe(`weft render: params file "bad.json" is not valid JSON: ${parseMessage}`);
  });

  it('rejects params that are not a JSON object', () => {
    expect(parse('--params', 'list.json')).toEqual({ error: 'weft render: params file "list.json" must hold a JSON object, not an array' });
  });

  it('rejects an --out that is not a PNG or has no directory', () => {
    expect(parse('--out', 'x.jpg')).toEqual({ error: 'weft render: --out must name a .png file, got "x.jpg"' });
    expect(parse('--out', 'missing/x.png')).toEqual({ error: 'weft render: cannot write "missing/x.png": directory "missing" does not exist' });
  });

  it('rejects unknown options and stray arguments', () => {
    expect(parse('--colour', 'red')).toEqual({ error: "weft render: unknown option '--colour'" });
    expect(parse('--width')).toEqual({ error: "weft render: option '--width <px>' argument missing" });
    expect(isArgsError(parse('extra'))).toBe(true);
  });

  it('rejects an unknown preset, listing the presets', () => {
    expect(parse('--preset', 'tweed')).toEqual({ error: `weft render: unknown preset "tweed"; choose one of ${presetNames.join(', ')}` });
    expect(isArgsError(parse('--preset', '../etc'))).toBe(true);
  });

  it('rejects a params file with bad values, naming every problem', () => {
    expect(parse('--params', 'wrong.json')).toEqual({
      error: 'weft render: params file "wrong.json" has 3 problems: threadsPerUnitU: 0 is out of range [1, 20000] (threads / UV unit); warpDiffuse: "blue" is not an sRGB colour like "#1a2b3c"; unknown parameter "sheen"; known: ' +
        Object.keys(parameterSpecs).join(', '),
    });
  });

  it('rejects an unknown --aa mode or --debug view', () => {
    expect(parse('--aa', 'taa')).toEqual({ error: 'weft render: unknown aa mode "taa"; choose one of none, lod, prefilter, lod+prefilter, analytic' });
    expect(parse('--debug', 'uv')).toEqual({ error: 'weft render: unknown debug view "uv"; choose one of none, lod' });
    expect((parse('--aa', 'lod+prefilter', '--debug', 'lod') as RenderRequest).aa).toBe('lod+prefilter');
  });

  it('rejects a bad --ssaa and a supersampled size over the limit', () => {
    expect(parse('--ssaa', '0')).toEqual({ error: 'weft render: --ssaa must be an integer from 1 to 8, got "0"' });
    expect(parse('--width', '4096', '--ssaa', '3')).toEqual({
      error: 'weft render: 4096x720 with --ssaa 3 needs a 12288x2160 render, over the 8192 limit; lower --ssaa or the size',
    });
  });
});
