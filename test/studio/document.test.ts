// The studio's document: every preset as a document survives its JSON file unchanged and gives back
// the preset's fabric; random valid documents (drafts of every kind, colourways, yarn values across
// the declared ranges) survive too, with a key order that does not depend on how the document was
// built; bad input (not JSON, a newer version, unknown fields, bad values, a bad draft) is refused
// with one message naming the source, every field and how many problems there are.
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { numberParamKeys, parameterSpecs, validateParams } from '../../src/model/params.ts';
import { presetNames, presets } from '../../src/model/presets.ts';
import {
  defaultDocument, DocumentError, documentFromJson, documentFromPreset, documentSchema, documentToJson, DRAPE_CM_PER_UV, fabricOf, parseDocument,
  yarnColourKeys, yarnNumberKeys, type StudioDocument,
} from '../../src/studio/document.ts';
import { studioDocument } from './documentArbitraries.ts';

/** The message `f` throws (a DocumentError), or fails. */
function messageOf(f: () => unknown): string {
  try {
    f();
  } catch (e) {
    expect(e).toBeInstanceOf(DocumentError);
    return (e as Error).message;
  }
  throw new Error('expected a DocumentError, nothing was thrown');
}

/** The DocumentError `f` throws, or fails. */
function errorOf(f: () => unknown): DocumentError {
  try {
    f();
  } catch (e) {
    expect(e).toBeInstanceOf(DocumentError);
    return e as DocumentError;
  }
  throw new Error('expected a DocumentError, nothing was thrown');
}

/** A deep copy to spoil. */
const copy = (doc: StudioDocument): Record<string, any> => structuredClone(doc) as Record<string, any>;

describe('the studio document', () => {
  it('has every number parameter but the density in its yarn, and the specular colours', () => {
    expect([...yarnNumberKeys].sort()).toEqual(numberParamKeys.filter((k) => k !== 'threadsPerUnitU' && k !== 'threadsPerUnitV').sort());
    expect([...yarnColourKeys].sort()).toEqual(['warpSpecular', 'weftSpecular']);
  });

  it('of every preset round-trips through JSON and gives back the preset\'s fabric', () => {
    for (const name of presetNames) {
      const doc = documentFromPreset(name);
      expect(documentSchema.safeParse(doc).success, name).toBe(true);
      const text = documentToJson(doc);
      expect(documentFromJson(text, `${name}.weft.json`), name).toEqual(doc);
      const fabric = fabricOf(doc, DRAPE_CM_PER_UV);
      expect(validateParams(fabric).ok, name).toBe(true);
      const preset = presets[name];
      expect(fabric.pattern, name).toEqual(preset.pattern);
      expect(fabric.threadsPerUnitU, name).toBeCloseTo(preset.threadsPerUnitU, 9);
      expect(fabric.threadsPerUnitV, name).toBeCloseTo(preset.threadsPerUnitV, 9);
      for (const k of [...yarnNumberKeys, ...yarnColourKeys, 'warpDiffuse', 'weftDiffuse'] as const) expect(fabric[k], `${name} ${k}`).toEqual(preset[k]);
      expect(fabric.warpColours, name).toEqual(preset.warpColours ?? []);
      expect(fabric.weftColours, name).toEqual(preset.weftColours ?? []);
    }
  });

  it('starts as denim on the drape, drafted on four shafts', () => {
    const doc = defaultDocument();
    expect(doc.colourways.list.map((c) => c.name)).toEqual(['3/1 denim twill']);
    expect(doc.scene.name).toBe('drape');
    expect(doc.draft).toMatchObject({ kind: 'treadling', shafts: 4, treadles: 4 });
    expect(doc.density.endsPerCm).toBeCloseTo(900 / 160, 12);
  });

  it('writes its JSON in the schema\'s key order, whatever the order it was built in', () => {
    const doc = documentFromPreset('tartan');
    const shuffled = Object.fromEntries(Object.entries(doc).reverse().map(([k, v]) => [k, v && typeof v === 'object' && !Array.isArray(v) ? Object.fromEntries(Object.entries(v).reverse()) : v]));
    const text = documentToJson(shuffled as unknown as StudioDocument);
    expect(text).toBe(documentToJson(doc));
    expect(Object.keys(JSON.parse(text))).toEqual(['version', 'name', 'draft', 'colourways', 'density', 'units', 'yarn', 'scene', 'wash', 'view', 'quality']);
    // Lists of numbers stay on one line; a stripe is one line.
    expect(text).toMatch(/"threading": \[1,2,3,4\]/);
    expect(text).toMatch(/\{ "count": 22, "diffuse": "#1d2a52" \}/);
  });

  it('keeps a name with awkward characters intact', () => {
    const doc = { ...documentFromPreset('plain'), name: 'a,"b": {c} ,' };
    expect(documentFromJson(documentToJson(doc), 'x.json').name).toBe('a,"b": {c} ,');
  });

  it('round-trips random valid documents through JSON', () => {
    fc.assert(
      fc.property(studioDocument(), (doc) => {
        expect(parseDocument(doc, 'random')).toEqual(doc);
        expect(documentFromJson(documentToJson(doc), 'random.weft.json')).toEqual(doc);
        // Its fabric validates wherever the density suits the scale.
        if (doc.density.endsPerCm * 10 <= 20000 && doc.density.picksPerCm * 10 <= 20000) expect(validateParams(fabricOf(doc, 10)).ok).toBe(true);
      }),
      { numRuns: 300 },
    );
  });

  it('keeps a drawdown\'s pattern identity while the draft is unchanged', () => {
    const doc = documentFromPreset('satin5');
    const a = fabricOf(doc, DRAPE_CM_PER_UV);
    const b = fabricOf({ ...doc, yarn: { ...doc.yarn, noiseAmount: 0.5 } }, DRAPE_CM_PER_UV);
    expect(b.pattern).toBe(a.pattern);
    expect(b.noiseAmount).toBe(0.5);
  });

  it('wears the active colourway', () => {
    const doc = documentFromPreset('plain');
    const second = { ...doc.colourways.list[0], name: 'Navy', warpDiffuse: '#101040', warpColours: [{ count: 3, diffuse: '#ff0000' }] };
    const fabric = fabricOf({ ...doc, colourways: { list: [doc.colourways.list[0], second], active: 1 } }, DRAPE_CM_PER_UV);
    expect(fabric.warpDiffuse).toBe('#101040');
    expect(fabric.warpColours).toEqual([{ count: 3, diffuse: '#ff0000' }]);
  });

  it('says when a density is too fine for the scene\'s uv scale', () => {
    const doc = { ...documentFromPreset('plain'), density: { endsPerCm: 300, picksPerCm: 20 } };
    expect(messageOf(() => fabricOf(doc, 160))).toBe(
      `the fabric of "Plain weave (cotton)": density.endsPerCm: 300 ends per cm on a scene of 160 cm a uv unit is 48000 a uv unit; the material weaves 1 to ${parameterSpecs.threadsPerUnitU.max}`,
    );
  });
});

describe('a bad document', () => {
  const good = () => copy(documentFromPreset('satin8'));

  it('that is not JSON is refused with the parser\'s words and position', () => {
    expect(messageOf(() => documentFromJson('{"version": 1,', 'weave.weft.json'))).toMatch(/^weave\.weft\.json: not JSON: /);
    expect(messageOf(() => documentFromJson('{"version": 1}\n x', 'weave.weft.json'))).toMatch(/^weave\.weft\.json: not JSON: .*position 16 \(line 2, column 2\)$/);
  });

  it('from a newer Weft says so, and an unknown version is named', () => {
    const doc = { ...good(), version: 2 };
    expect(messageOf(() => documentFromJson(JSON.stringify(doc), 'weave.weft.json'))).toBe('weave.weft.json: made by a newer Weft (version 2); this studio reads version 1');
    expect(messageOf(() => parseDocument({ ...good(), version: 0 }, 'weave.weft.json'))).toBe('weave.weft.json: version: 0 is not a Weft document version; this studio reads version 1');
    expect(messageOf(() => parseDocument([1], 'weave.weft.json'))).toBe('weave.weft.json: expected a Weft studio document (a JSON object), got [1]');
  });

  it('with an unknown field names it and the known ones', () => {
    expect(messageOf(() => parseDocument({ ...good(), colour: 'red' }, 'weave.weft.json'))).toBe(
      'weave.weft.json: unknown field "colour"; a Weft studio document has version, name, draft, colourways, density, units, yarn, scene, wash, view, quality',
    );
    const d = good();
    d.yarn.shininess = 3;
    expect(messageOf(() => parseDocument(d, 'w.json'))).toMatch(/^w\.json: yarn: unknown field "shininess"; the yarn has exponentAlong, exponentAcross, fresnelF0, /);
    const e = good();
    e.draft.colour = 1;
    expect(messageOf(() => parseDocument(e, 'w.json'))).toBe('w.json: draft: unknown field "colour"; a treadling draft has kind, shafts, treadles, threading, tieup, treadling');
  });

  it('with two bad fields names both and counts them', () => {
    const d = good();
    expect(d.draft.shafts).toBe(8);
    d.yarn.fresnelF0 = 3;
    d.draft.threading[4] = 9;
    expect(messageOf(() => parseDocument(d, 'weave.weft.json'))).toBe(
      'weave.weft.json: 2 problems: draft.threading: end 5 is on shaft 9, but the draft has 8 shafts; yarn.fresnelF0: 3 is out of range [0, 1]',
    );
  });

  it('with a bad draft names each of its problems, folded ones counted', () => {
    const d = good();
    d.draft.tieup = d.draft.tieup.slice(0, 7);
    d.draft.treadling[0] = 12;
    expect(messageOf(() => parseDocument(d, 'w.json'))).toBe(
      'w.json: 2 problems: draft.tieup: 7 treadles tied up, but the draft has 8 treadles; draft.treadling: pick 1 presses treadle 12, but the draft has 8 treadles',
    );
    const e = good();
    e.draft.threading = e.draft.threading.map(() => 40);
    const message = messageOf(() => parseDocument(e, 'w.json'));
    expect(message).toMatch(/^w\.json: 8 problems: draft\.threading: end 1 is on shaft 40, but the draft has 8 shafts; /);
    expect(message).toMatch(/; draft\.threading: 3 more problems$/);
    expect(messageOf(() => parseDocument({ ...good(), draft: { kind: 'loom' } }, 'w.json'))).toBe("w.json: draft.kind: 'loom' is not treadling, liftplan or drawdown");
    const wide = { kind: 'drawdown', pattern: { rows: [Array.from({ length: 1025 }, () => 0)] } };
    expect(messageOf(() => parseDocument({ ...good(), draft: wide }, 'w.json'))).toBe('w.json: draft.pattern: 1025 ends; a draft has 1..1024 ends');
  });

  it('with bad colourways, density, scene, wash, view and quality names each field', () => {
    const d = good();
    const first = d.colourways.list[0];
    d.colourways.list.push({ ...first, name: first.name.toUpperCase(), warpDiffuse: 'navy', warpColours: [{ count: 0, diffuse: '#000000' }, { count: 2, diffuse: '#00000g' }] });
    d.colourways.active = 2;
    d.density.endsPerCm = 0;
    delete d.units;
    d.scene.lighting = 'disco';
    d.wash.seed = 1.5;
    d.view = { position: [0, 1], target: [0, 0, 0] };
    d.quality.footprintSlices = 3;
    const error = errorOf(() => parseDocument(d, 'w.json'));
    expect(error.message.startsWith('w.json: 11 problems: colourways.list[1].warpDiffuse: "navy" is not')).toBe(true);
    expect(error.problems).toEqual([
      'colourways.list[1].warpDiffuse: "navy" is not an sRGB colour like "#1a2b3c"',
      'colourways.list[1].warpColours[0].count: 0 is not a whole thread count in [1, 4096]',
      'colourways.list[1].warpColours[1].diffuse: "#00000g" is not an sRGB colour like "#1a2b3c"',
      'colourways.list[1].name: "8-HARNESS SATIN" is also colourway 0\'s name; names must differ',
      'colourways.active: 2 is not a colourway; there are 2 (0 to 1)',
      'density.endsPerCm: 0 is out of range [1, 400] ends per cm',
      'units: missing',
      'scene.lighting: "disco" is not one of "room", "softbox", "daylight", "spotlight"',
      'wash.seed: 1.5 is not a whole number in [0, 9007199254740991]',
      'view.position: expected a point [x, y, z] in metres, got [0,1]',
      'quality.footprintSlices: 3 is not one of 1, 2, 4',
    ]);
    // Not an object where one is expected, and the wrong kind of value.
    expect(errorOf(() => parseDocument({ ...good(), colourways: { list: [{ name: 7 }], active: 'x' } }, 'w.json')).problems).toEqual([
      'colourways.list[0].name: expected a colourway name (text), got 7',
      'colourways.list[0].warpDiffuse: expected an sRGB colour like "#1a2b3c", got nothing',
      'colourways.list[0].weftDiffuse: expected an sRGB colour like "#1a2b3c", got nothing',
      'colourways.list[0].warpColours: missing',
      'colourways.list[0].weftColours: missing',
      'colourways.active: expected the index of the colourway the fabric wears, got "x"',
    ]);
  });

  it('with a repeated colourway name or an active index past the list says so', () => {
    const d = good();
    const first = d.colourways.list[0];
    d.colourways.list.push({ ...first, name: first.name.toUpperCase() });
    d.colourways.active = 2;
    expect(messageOf(() => parseDocument(d, 'w.json'))).toBe(
      `w.json: 2 problems: colourways.list[1].name: "${first.name.toUpperCase()}" is also colourway 0's name; names must differ; colourways.active: 2 is not a colourway; there are 2 (0 to 1)`,
    );
  });

  it('with a missing yarn value names it', () => {
    const d = good();
    delete d.yarn.noiseAmount;
    expect(messageOf(() => parseDocument(d, 'w.json'))).toBe('w.json: yarn.noiseAmount: expected a number, got nothing');
  });
});
