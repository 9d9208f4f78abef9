import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { isArgsError, loadRenderRequest, parseRenderArgs, type RenderRequest } from '../../src/cli/args.ts';
import { pageInputs } from '../../src/cli/renderInputs.ts';
import { encodeWashPng } from '../../src/cli/washFile.ts';
import { jeansRegions, metresPerUv } from '../../src/three/scenes/index.ts';
import { presetDensities, presetNames, presets, twillPattern } from '../../src/model/presets.ts';
import { writeWif } from '../../src/model/wif/write.ts';
import { parameterSpecs } from '../../src/model/params.ts';
import { aaModes } from '../../src/model/modes.ts';

let dir: string;
beforeAll(() => {
  dir = mkdtempSync(join(tmpdir(), 'weft-args-'));
  writeFileSync(join(dir, 'good.json'), '{ "threadsPerUnitU": 40 }');
  writeFileSync(join(dir, 'bad.json'), '{ "threadsPerUnitU": 40, }');
  writeFileSync(join(dir, 'wrong.json'), '{ "threadsPerUnitU": 0, "warpDiffuse": "blue", "sheen": 1 }');
  writeFileSync(join(dir, 'unknowns.json'), '{ "foo": 1, "bar": 2 }');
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
      slices: 4,
      footprintFilter: 'box',
      timeoutMs: 300_000,
      verbose: false,
      fabric: presets.denim,
      notes: [
        "density 5.6 x 4.4 ends x picks per cm (14 x 11 EPI x PPI), from the preset's threadsPerUnitU/V, coarser than its real cloth for legibility (--true-scale weaves that); on drape, 160 cm a uv unit: 900 x 700 threads per uv unit",
      ],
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
      slices: 4,
      footprintFilter: 'box',
      timeoutMs: 300_000,
      verbose: false,
      fabric: { ...presets.redTwill, threadsPerUnitU: 40 },
      notes: [expect.stringMatching(/^density 0\.3 x 4\.4 .*, from --params \(its threadsPerUnitU\/V\); on sphere, /)],
    });
    expect((parse('--width', '8192', '--height', '8192', '--ssaa', '1') as RenderRequest).width).toBe(8192);
  });

  it('rejects an unknown scene', () => {
    expect(parse('--scene', 'cube')).toEqual({ error: 'weft render: unknown scene "cube"; choose one of drape, sphere, plane, jeans' });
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
    // Two unknown keys are two problems (zod reports them as one issue).
    const known = `known: ${Object.keys(parameterSpecs).join(', ')}`;
    expect(parse('--params', 'unknowns.json')).toEqual({ error: `weft render: params file "unknowns.json" has 2 problems: unknown parameter "foo"; ${known}; unknown parameter "bar"; ${known}` });
  });

  it('rejects an unknown --aa mode or --debug view', () => {
    expect(parse('--aa', 'taa')).toEqual({ error: `weft render: unknown aa mode "taa"; choose one of ${aaModes.join(', ')}` });
    expect(parse('--debug', 'uv')).toEqual({ error: 'weft render: unknown debug view "uv"; choose one of none, lod' });
    expect((parse('--aa', 'lod+prefilter', '--debug', 'lod') as RenderRequest).aa).toBe('lod+prefilter');
  });

  it('--side picks the faces drawn; without it the scene chooses', () => {
    expect(parse('--side', 'both')).toEqual({ error: 'weft render: unknown side "both"; choose one of front, back, double' });
    expect((parse('--side', 'double') as RenderRequest).side).toBe('double');
    expect((parse('--scene', 'jeans') as RenderRequest).side).toBeUndefined();
  });

  it('takes --slices 1, 2 or 4 (default 4) and rejects anything else', () => {
    expect((parse() as RenderRequest).slices).toBe(4);
    expect((parse('--slices', '1') as RenderRequest).slices).toBe(1);
    expect(parse('--slices', '3')).toEqual({ error: 'weft render: --slices must be one of 1, 2, 4, got "3"' });
    expect(parse('--slices', '2.0')).toEqual({ error: 'weft render: --slices must be one of 1, 2, 4, got "2.0"' });
  });

  it('takes --footprint-filter box (default) or low-pass and rejects anything else', () => {
    expect((parse() as RenderRequest).footprintFilter).toBe('box');
    expect((parse('--footprint-filter', 'low-pass') as RenderRequest).footprintFilter).toBe('lowPass');
    expect(parse('--footprint-filter', 'gauss')).toEqual({ error: 'weft render: --footprint-filter must be low-pass or box, got "gauss"' });
  });

  it('rejects a bad --ssaa and a supersampled size over the limit', () => {
    expect(parse('--ssaa', '0')).toEqual({ error: 'weft render: --ssaa must be an integer from 1 to 8, got "0"' });
    expect(parse('--width', '4096', '--ssaa', '3')).toEqual({
      error: 'weft render: 4096x720 with --ssaa 3 is over the 2730 px a side that supersampling allows at --ssaa 3 (8192 / 3); lower --ssaa or the size',
    });
  });

  it('takes --timeout in seconds (default 300) and --verbose, and rejects a bad timeout', () => {
    const byDefault = parse() as RenderRequest;
    expect([byDefault.timeoutMs, byDefault.verbose]).toEqual([300_000, false]);
    const given = parse('--timeout', '2.5', '--verbose') as RenderRequest;
    expect([given.timeoutMs, given.verbose]).toEqual([2500, true]);
    for (const bad of ['0', '-3', 'soon', '1e3', '86401']) {
      expect(parse('--timeout', bad)).toEqual({ error: `weft render: --timeout must be a number of seconds from 1 to 86400, got "${bad}"` });
    }
  });

  it('refuses a params file over the size limit before reading it', () => {
    const big = join(mkdtempSync(join(tmpdir(), 'weft-params-')), 'big.json');
    writeFileSync(big, ' '.repeat(32 * 1024 * 1024 + 1));
    expect(parse('--params', big)).toEqual({ error: `weft render: params file "${big}" is 33,554,433 bytes, over the limit of 32 MiB` });
  });
});

describe('--scene jeans, --wash, --wash-strength, --garment', () => {
  const square = { uMin: 0, uMax: 1, vMin: 0, vMax: 1 };
  const quadObj = ['o quad', 'v 0 0 0', 'v 1 0 0', 'v 1 2 0', 'v 0 2 0', 'vt 0 0', 'vt 0.5 0', 'vt 0.5 1', 'vt 0 1', 'f 1/1 2/2 3/3', 'f 1/1 3/3 4/4'].join('\n');
  beforeAll(() => {
    const ramp = (width: number, height: number) => ({ width, height, data: Float32Array.from({ length: width * height }, (_, i) => (i % width) / width), bounds: square });
    writeFileSync(join(dir, 'square.png'), encodeWashPng(ramp(8, 8)));
    const jeans = jeansRegions().bounds;
    writeFileSync(join(dir, 'jeans.png'), encodeWashPng(ramp(64, Math.round((64 * (jeans.vMax - jeans.vMin)) / (jeans.uMax - jeans.uMin)))));
    writeFileSync(join(dir, 'half.png'), encodeWashPng(ramp(4, 8)));
    writeFileSync(join(dir, 'flat.png'), encodeWashPng({ ...ramp(8, 8), data: new Float32Array(64).fill(0.5) }));
    writeFileSync(join(dir, 'text.png'), 'hello, wash');
    writeFileSync(join(dir, 'empty.jpg'), '');
    writeFileSync(join(dir, 'quad.obj'), quadObj);
    writeFileSync(join(dir, 'nouv.obj'), quadObj.split('\n').filter((l) => !l.startsWith('vt')).join('\n').replace(/\/\d/g, ''));
  });
  const load = async (...argv: string[]) => loadRenderRequest(parse(...argv));

  it('accepts the jeans scene', () => {
    const r = parse('--scene', 'jeans') as RenderRequest;
    expect([r.scene, r.out]).toEqual(['jeans', 'denim-jeans.png']);
  });

  it('takes an integer --wash as a seed, with an optional strength', () => {
    expect((parse('--scene', 'jeans', '--wash', '7') as RenderRequest).wash).toEqual({ kind: 'seed', seed: 7 });
    expect((parse('--wash', '0', '--wash-strength', '0.25') as RenderRequest).wash).toEqual({ kind: 'seed', seed: 0, strength: 0.25 });
    expect(pageInputs(parse('--wash', '3', '--wash-strength', '1') as RenderRequest)).toEqual({ wash: { seed: 3, strength: 1 } });
  });

  it('rejects a --wash that is neither a seed nor an image file, and a bad strength', () => {
    for (const v of ['abc', '-3', '2.5', 'wash.tif']) {
      expect(parse('--wash', v)).toEqual({ error: `weft render: --wash must be an integer seed or a .png or .jpg wash map, got "${v}"` });
    }
    expect(parse('--wash', '99999999999999999')).toEqual({ error: 'weft render: --wash seed must be at most 9007199254740991, got "99999999999999999"' });
    expect(parse('--wash', 'missing.png')).toEqual({ error: 'weft render: wash map "missing.png" does not exist' });
    for (const v of ['2', '-0.1', 'half', '']) {
      expect(parse('--wash', '1', '--wash-strength', v)).toEqual({ error: `weft render: --wash-strength must be a number from 0 to 1, got "${v}"` });
    }
    expect(parse('--wash-strength', '0.5')).toEqual({ error: 'weft render: --wash-strength needs --wash' });
  });

  it('rejects a --garment that is not a glTF, GLB or OBJ file, or is missing', () => {
    expect(parse('--garment', 'jeans.fbx')).toEqual({ error: 'weft render: --garment must name a .glb, .gltf or .obj file, got "jeans.fbx"' });
    expect(parse('--garment', 'gone.glb')).toEqual({ error: 'weft render: garment file "gone.glb" does not exist' });
  });

  it('rejects unknown options next to the new ones', () => {
    expect(parse('--wash-seed', '3')).toEqual({ error: "weft render: unknown option '--wash-seed'" });
    expect(parse('--wash')).toEqual({ error: "weft render: option '--wash <seed|file>' argument missing" });
  });

  it('reads a wash map file against the scene\'s uv range: 0..1, or the jeans\' layout', async () => {
    const plain = (await load('--wash', 'square.png', '--wash-strength', '0.5')) as RenderRequest;
    expect(plain.wash).toMatchObject({ kind: 'file', file: 'square.png', path: join(dir, 'square.png'), strength: 0.5, map: { width: 8, height: 8, bounds: square } });
    const jeans = (await load('--scene', 'jeans', '--wash', 'jeans.png')) as RenderRequest;
    expect(jeans.wash?.kind === 'file' && jeans.wash.map?.bounds).toEqual(jeansRegions().bounds);
    const page = pageInputs(plain);
    expect(page.wash).toMatchObject({ width: 8, height: 8, bounds: square, strength: 0.5 });
    const bytes = Buffer.from((page.wash as { data: string }).data, 'base64');
    expect([...bytes.subarray(0, 8)]).toEqual([0, 32, 64, 96, 128, 159, 191, 223]);
    expect(((await load('--wash', 'flat.png')) as RenderRequest).warnings).toEqual(['flat.png has one value everywhere (0.502): the wash will be uniform']);
  });

  it('names a bad wash map file in one line', async () => {
    expect(await load('--wash', 'text.png')).toEqual({ error: 'weft render: bad wash map: text.png is not a PNG or JPEG image: it starts with 68 65 6c 6c 6f 2c 20 77 "hello, w"' });
    expect(await load('--wash', 'empty.jpg')).toEqual({ error: 'weft render: bad wash map: empty.jpg is empty (0 bytes)' });
    const r = await load('--scene', 'jeans', '--wash', 'square.png');
    expect(isArgsError(r) && r.error).toMatch(/^weft render: bad wash map: square\.png is 8 x 8 \(aspect 1\.000\), but the garment's uv range u 0\.0000\.\.0\.8572, v 0\.0000\.\.0\.6893 has aspect 1\.244 [^\n]*e\.g\. 16 x 13$/);
  });

  it('loads a --garment with its uvs, and validates the wash map against its uv range', async () => {
    const r = (await load('--garment', 'quad.obj', '--wash', 'half.png')) as RenderRequest;
    expect(r.out).toBe('denim-quad.png');
    expect(r.garment).toMatchObject({ file: 'quad.obj', path: join(dir, 'quad.obj'), uvBounds: { uMin: 0, uMax: 0.5, vMin: 0, vMax: 1 } });
    const page = pageInputs(r);
    expect(page.garment?.fileName).toBe('quad.obj');
    expect(Buffer.from(page.garment!.base64!, 'base64').toString()).toBe(quadObj);
    // Given where the harness serves the bytes, the page fetches them instead.
    expect(pageInputs(r, '/__weft-input/0/quad.obj').garment).toEqual({ fileName: 'quad.obj', url: '/__weft-input/0/quad.obj', up: 'y', units: 'm' });
    expect(isArgsError(await load('--garment', 'quad.obj', '--wash', 'square.png'))).toBe(true);
    expect(await load('--garment', 'nouv.obj')).toEqual({ error: 'weft render: bad garment: nouv.obj has no texture coordinates (vt); Weft needs uvs along the warp' });
  });
});

describe('--wif, --density, --true-scale', () => {
  const cm = metresPerUv.drape * 100;
  const plainWif = writeWif(twillPattern(2, 2), { warpColours: ['#aa0000', '#aa0000', '#ffffff', '#ffffff'], weftColours: ['#0000aa'], endsPerCm: 25, picksPerCm: 16 });
  beforeAll(() => {
    writeFileSync(join(dir, 'twill.wif'), plainWif);
    writeFileSync(join(dir, 'bare.wif'), writeWif(twillPattern(3, 1)));
    writeFileSync(join(dir, 'broken.wif'), plainWif.replace('[TREADLING]\n1=1', '[TREADLING]\n1=x'));
    writeFileSync(join(dir, 'tp.json'), '{ "threadsPerUnitU": 1000 }');
  });
  const request = (...argv: string[]) => {
    const r = parse(...argv);
    if (isArgsError(r)) throw new Error(r.error);
    return r;
  };

  it('weaves the draft, its colours and density, in the plain preset\'s yarns unless --preset says otherwise', () => {
    const r = request('--wif', 'twill.wif');
    expect([r.preset, r.out, r.wif]).toEqual(['plain', 'twill-drape.png', { file: 'twill.wif', path: join(dir, 'twill.wif') }]);
    expect(r.fabric.pattern).toEqual(twillPattern(2, 2));
    expect(r.fabric.warpColours).toEqual([{ count: 2, diffuse: '#aa0000' }, { count: 2, diffuse: '#ffffff' }]);
    expect([r.fabric.weftColours, r.fabric.weftDiffuse]).toEqual([undefined, '#0000aa']);
    expect(r.fabric.threadsPerUnitU).toBeCloseTo(25 * cm, 6);
    expect(r.fabric.threadsPerUnitV).toBeCloseTo(16 * cm, 6);
    expect(r.fabric.exponentAlong).toBe(presets.plain.exponentAlong);
    expect(r.warnings).toBeUndefined();
    expect(r.notes).toEqual(['density 25.0 x 16.0 ends x picks per cm (64 x 41 EPI x PPI), from twill.wif\'s thread spacing; on drape, 160 cm a uv unit: 4000 x 2560 threads per uv unit']);
    const satin = request('--wif', 'twill.wif', '--preset', 'satin5');
    expect([satin.preset, satin.fabric.exponentAlong, satin.fabric.pattern]).toEqual(['satin5', presets.satin5.exponentAlong, twillPattern(2, 2)]);
  });

  it('weaves a draft without spacing at 20 x 20 per cm, with a warning; --density chooses instead', () => {
    const r = request('--wif', 'bare.wif');
    expect([r.fabric.threadsPerUnitU, r.fabric.threadsPerUnitV]).toEqual([20 * cm, 20 * cm]);
    expect(r.warnings).toEqual([
      `bare.wif gives no warp colours: warp threads are ${presets.plain.warpDiffuse}`,
      `bare.wif gives no weft colours: weft threads are ${presets.plain.weftDiffuse}`,
      'bare.wif gives no thread spacing: woven at 20.0 x 20.0 ends x picks per cm (51 x 51 EPI x PPI)',
    ]);
    expect(r.notes![0]).toMatch(/^density 20\.0 x 20\.0 .*, from the default for a draft without spacing; on drape/);
    const d = request('--wif', 'bare.wif', '--density', '28x20/cm');
    expect([d.fabric.threadsPerUnitU, d.fabric.threadsPerUnitV]).toEqual([28 * cm, 20 * cm]);
    expect(d.warnings).toHaveLength(2); // the colours; not the spacing: --density chose
    expect(d.notes![0]).toMatch(/^density 28\.0 x 20\.0 .*, from --density;/);
    const over = request('--wif', 'twill.wif', '--density', '70x50/in', '--scene', 'sphere');
    expect(over.fabric.threadsPerUnitU).toBeCloseTo((70 / 2.54) * metresPerUv.sphere * 100, 9);
    expect(over.fabric.warpColours).toHaveLength(2);
    expect(over.warnings).toEqual(['--density 70x50/in replaces twill.wif\'s own 25.0 x 16.0 ends x picks per cm (64 x 41 EPI x PPI)']);
  });

  it('weaves a preset at --density or at its real cloth with --true-scale; --params still overrides', () => {
    const d = request('--preset', 'denim', '--density', '70x44/in');
    expect(d.fabric.threadsPerUnitU).toBeCloseTo((70 / 2.54) * cm, 9);
    expect(d.fabric.pattern).toBe(presets.denim.pattern);
    const t = request('--preset', 'tartan', '--true-scale');
    expect([t.fabric.threadsPerUnitU, t.fabric.threadsPerUnitV]).toEqual([presetDensities.tartan.endsPerCm * cm, presetDensities.tartan.picksPerCm * cm]);
    expect(t.fabric.warpColours).toBe(presets.tartan.warpColours);
    expect(t.notes![0]).toContain(`from --true-scale: tartan's real cloth, ${presetDensities.tartan.source}`);
    const p = request('--wif', 'twill.wif', '--params', 'tp.json');
    expect(p.fabric.threadsPerUnitU).toBe(1000);
    expect(p.notes![0]).toMatch(/^density 6\.3 x 16\.0 .*, from --params \(its threadsPerUnitU\/V\); on drape, 160 cm a uv unit: 1000 x 2560/);
    expect(request('--preset', 'denim').notes![0]).toMatch(/^density 5\.6 x 4\.4 .*, from the preset's threadsPerUnitU\/V/);
  });

  it('takes a garment file\'s uvs as metres', async () => {
    writeFileSync(join(dir, 'g.obj'), ['v 0 0 0', 'v 1 0 0', 'v 1 1 0', 'vt 0 0', 'vt 1 0', 'vt 1 1', 'f 1/1 2/2 3/3'].join('\n'));
    const r = request('--garment', 'g.obj', '--density', '30/cm');
    expect(r.fabric.threadsPerUnitU).toBe(3000);
    expect(r.notes![0]).toContain("on the garment's uvs taken as metres, 100 cm a uv unit");
    expect(r.out).toBe('denim-g.png');
    const loaded = (await loadRenderRequest(parse('--garment', 'g.obj', '--wif', 'bare.wif'))) as RenderRequest;
    expect(loaded.warnings).toContain('bare.wif gives no thread spacing: woven at 20.0 x 20.0 ends x picks per cm (51 x 51 EPI x PPI)');
    expect(loaded.out).toBe('bare-g.png');
  });

  it('refuses a bad --density, clashing options, and a density the scene cannot hold, in one line', () => {
    expect(parse('--density', '28x20')).toEqual({ error: 'weft render: --density: "28x20" is not a thread density like 28x20/cm (ends x picks per cm) or 70x50/in (EPI x PPI)' });
    expect(parse('--density', '500/cm')).toEqual({ error: 'weft render: --density: "500/cm": 500.0 ends per cm is outside 1 to 400' });
    expect(parse('--true-scale', '--density', '20/cm')).toEqual({ error: 'weft render: --true-scale and --density both set the density; give one of them' });
    expect(parse('--true-scale', '--wif', 'twill.wif')).toEqual({ error: "weft render: --true-scale weaves a preset at its real cloth's density; a --wif draft is woven at its own (or give --density)" });
    expect(parse('--density', '200/cm')).toEqual({
      error: 'weft render: --density 200/cm (200.0 x 200.0 ends x picks per cm (508 x 508 EPI x PPI)) on drape, 160 cm a uv unit is 32000 x 32000 threads per uv unit; threadsPerUnitU/V must be 1 to 20000, 0.00625 to 125 threads per cm here',
    });
  });

  it('refuses a missing or broken --wif file in one line naming the file and the line', () => {
    expect(parse('--wif', 'gone.wif')).toEqual({ error: 'weft render: WIF file "gone.wif" does not exist' });
    expect(parse('--wif', '.')).toEqual({ error: 'weft render: WIF file "." is a directory' });
    const line = plainWif.replace('[TREADLING]\n1=1', '[TREADLING]\n1=x').split('\n').indexOf('1=x') + 1;
    const r = parse('--wif', 'broken.wif');
    expect(isArgsError(r) && r.error).toMatch(new RegExp(`^weft render: broken\\.wif:${line}: [^\\n]*'x'[^\\n]*$`));
  });
});
