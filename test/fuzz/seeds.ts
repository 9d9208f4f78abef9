// The fuzzer's seeds: small valid files of every format Weft reads, made by Weft's own writers or
// the libraries it reads them with, for the mutator (mutate.ts) to damage. WIF from the presets
// (`weft wif export`) and a hand-written liftplan draft; an OBJ grid with uvs and normals; a glTF
// and a GLB of test/helpers/gltf.ts's quad; PNG (RGBA and grey) and JPEG wash maps of 2:1 aspect;
// `--params` override files; studio documents of several presets.
import { encode as encodeJpeg } from 'jpeg-js';
import { PNG } from 'pngjs';
import { presetWif } from '../../src/cli/wif.ts';
import { presets } from '../../src/model/presets.ts';
import { documentFromPreset, documentToJson } from '../../src/studio/document.ts';
import { gltfQuad } from '../helpers/gltf.ts';

// ---------------------------------------------------------------------------------------------
// WIF

/** A dobby draft: a liftplan with colours, spacing in inches and a thickness per pick. */
const LIFTPLAN_WIF = `[WIF]
Version=1.1
Date=April 20, 1997
Developers=Weft
Source Program=Fuzz seed
[CONTENTS]
COLOR PALETTE=true
COLOR TABLE=true
TEXT=true
WEAVING=true
WARP=true
WEFT=true
THREADING=true
LIFTPLAN=true
WARP COLORS=true
WEFT THICKNESS=true
[TEXT]
Title=Dobby seed
[WEAVING]
Shafts=4
Rising Shed=true
[WARP]
Threads=6
Units=Inches
Spacing=0.04
Color=1
[WEFT]
Threads=4
Units=Inches
Spacing=0.05
Color=2
[COLOR PALETTE]
Entries=3
Range=0,255
[COLOR TABLE]
1=20,30,120
2=230,225,210
3=200,40,40
[THREADING]
1=1
2=2
3=3
4=4
5=1,3
6=2
[LIFTPLAN]
1=1,2
2=2,3
3=3,4
4=4,1
[WARP COLORS]
2=3
5=3
[WEFT THICKNESS]
1=0.02
3=0.03
`;

/** WIF files as `weft wif export` writes them (a plain, a twill, a striped and a checked preset) and a liftplan draft. */
export function wifSeeds(): string[] {
  const exported = ['plain', 'denim', 'herringbone', 'gingham', 'tartan'].map((name) => {
    const text = presetWif(name, 'fuzz');
    if (text === undefined) throw new Error(`no preset ${name}`);
    return text;
  });
  return [...exported, LIFTPLAN_WIF];
}

// ---------------------------------------------------------------------------------------------
// Garments

/** An n x n quad grid over [0, 1]^2 as OBJ, with a uv and a normal per vertex and faces v/vt/vn. */
export function objGrid(n = 3): string {
  const lines = ['# fuzz seed: a grid', 'mtllib none.mtl', 'o grid', 'g cloth'];
  for (let j = 0; j <= n; j++) for (let i = 0; i <= n; i++) lines.push(`v ${i / n} ${j / n} ${((i + j) % 2) * 0.01}`);
  for (let j = 0; j <= n; j++) for (let i = 0; i <= n; i++) lines.push(`vt ${i / n} ${j / n}`);
  lines.push('vn 0 0 1', 'usemtl cloth', 's 1');
  const k = (i: number, j: number): number => j * (n + 1) + i + 1;
  for (let j = 0; j < n; j++) {
    for (let i = 0; i < n; i++) {
      const [a, b, c, d] = [k(i, j), k(i + 1, j), k(i + 1, j + 1), k(i, j + 1)];
      lines.push(`f ${a}/${a}/1 ${b}/${b}/1 ${c}/${c}/1`, `f ${a}/${a}/1 ${c}/${c}/1 ${d}/${d}/1 `);
    }
  }
  return lines.join('\n') + '\n';
}

/** test/helpers/gltf.ts's quad as a self-contained .gltf: its buffer a base64 data: URI. */
export function gltfJson(): Record<string, unknown> {
  const { json, bin } = gltfQuad();
  (json.buffers as Array<Record<string, unknown>>)[0]!.uri = `data:application/octet-stream;base64,${Buffer.from(bin).toString('base64')}`;
  return json;
}

// ---------------------------------------------------------------------------------------------
// Wash maps: 2:1, to match WASH_UV_BOUNDS.

export const WASH_WIDTH = 16;
export const WASH_HEIGHT = 8;
export const WASH_UV_BOUNDS = { uMin: 0, uMax: 1, vMin: 0, vMax: 0.5 };

function washRgba(): Uint8Array {
  const data = new Uint8Array(4 * WASH_WIDTH * WASH_HEIGHT);
  for (let i = 0; i < WASH_WIDTH * WASH_HEIGHT; i++) {
    const g = ((i % WASH_WIDTH) * 16 + Math.floor(i / WASH_WIDTH) * 8) & 0xff;
    data.set([g, 255 - g, g, 255], 4 * i);
  }
  return data;
}

/** The wash map as PNGs: RGBA and 8-bit grey. */
export function pngSeeds(): Uint8Array[] {
  const png = new PNG({ width: WASH_WIDTH, height: WASH_HEIGHT });
  png.data.set(washRgba());
  return [new Uint8Array(PNG.sync.write(png)), new Uint8Array(PNG.sync.write(png, { colorType: 0 }))];
}

/** The wash map as a baseline JPEG. */
export function jpegSeeds(): Uint8Array[] {
  return [new Uint8Array(encodeJpeg({ width: WASH_WIDTH, height: WASH_HEIGHT, data: washRgba() }, 85).data)];
}

// ---------------------------------------------------------------------------------------------
// Fabric JSON

/** `--params` files: a few overrides with colour plans, and a whole preset's parameters. */
export function paramsSeeds(): unknown[] {
  return [
    { exponentAlong: 80, fresnelF0: 0.05, warpDiffuse: '#203060', pattern: { rows: [[1, 1, 0], [0, 1, 1], [1, 0, 1]] } },
    { warpColours: [{ count: 4, diffuse: '#aa2020' }, { count: 2, diffuse: '#202020', specular: '#ffffff' }], weftColours: [] },
    structuredClone(presets.tartan),
  ];
}

/** Studio documents as the studio saves them (documentToJson), parsed back to trees. */
export function documentSeeds(): unknown[] {
  return (['denim', 'tartan', 'herringbone'] as const).map((name) => JSON.parse(documentToJson(documentFromPreset(name))));
}
