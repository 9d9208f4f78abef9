// fast-check arbitraries of valid studio documents, for the round-trip properties of the
// document's JSON file (document.test.ts) and its link (persist.test.ts): random drafts of the
// three kinds, colourways with unique names and random plans, yarn values within the parameters'
// declared ranges, and random scenes, washes, views and quality settings.
import fc from 'fast-check';
import { FOOTPRINT_FILTER_CHOICES, FOOTPRINT_SLICE_CHOICES } from '../../src/model/analytic/footprint.ts';
import type { Draft } from '../../src/model/draft.ts';
import { aaModes } from '../../src/model/modes.ts';
import { parameterSpecs, type NumberSpec } from '../../src/model/params.ts';
import type { ThreadStripe } from '../../src/model/threadColours.ts';
import type { Colourway } from '../../src/studio/colourways.ts';
import { DENSITY_PER_CM, sceneChoices, STUDIO_DOCUMENT_VERSION, unitChoices, washModes, yarnColourKeys, yarnNumberKeys, type StudioDocument, type Yarn } from '../../src/studio/document.ts';
import { backgroundNames, lightingNames } from '../../src/studio/lighting.ts';

/** A double in [min, max], never NaN and never -0 (JSON writes -0 as 0). */
export const number = (min: number, max: number) => fc.double({ min, max, noNaN: true }).map((x) => (Object.is(x, -0) ? 0 : x));

export const hex = fc.integer({ min: 0, max: 0xffffff }).map((n) => '#' + n.toString(16).padStart(6, '0'));

/** 1-based numbers up to `max`, ascending, each once (a tie-up or liftplan line). */
const line = (max: number) => fc.uniqueArray(fc.integer({ min: 1, max }), { maxLength: max }).map((l) => l.sort((a, b) => a - b));

export const draft = (maxThreads = 48): fc.Arbitrary<Draft> =>
  fc.oneof(
    fc.record({ shafts: fc.integer({ min: 1, max: 12 }), treadles: fc.integer({ min: 1, max: 12 }) }).chain(({ shafts, treadles }) =>
      fc.record({
        kind: fc.constant('treadling' as const),
        shafts: fc.constant(shafts),
        treadles: fc.constant(treadles),
        threading: fc.array(fc.integer({ min: 0, max: shafts }), { minLength: 1, maxLength: maxThreads }),
        tieup: fc.array(line(shafts), { minLength: treadles, maxLength: treadles }),
        treadling: fc.array(fc.integer({ min: 0, max: treadles }), { minLength: 1, maxLength: maxThreads }),
      }),
    ),
    fc.integer({ min: 1, max: 64 }).chain((shafts) =>
      fc.record({
        kind: fc.constant('liftplan' as const),
        shafts: fc.constant(shafts),
        threading: fc.array(fc.integer({ min: 0, max: shafts }), { minLength: 1, maxLength: maxThreads }),
        liftplan: fc.array(line(shafts), { minLength: 1, maxLength: maxThreads }),
      }),
    ),
    fc.record({ w: fc.integer({ min: 1, max: 16 }), h: fc.integer({ min: 1, max: 16 }) }).chain(({ w, h }) =>
      fc.record({
        kind: fc.constant('drawdown' as const),
        pattern: fc.record({ rows: fc.array(fc.array(fc.integer({ min: 0, max: 1 }), { minLength: w, maxLength: w }), { minLength: h, maxLength: h }) }),
      }),
    ),
  );

const stripe: fc.Arbitrary<ThreadStripe> = fc.record({ count: fc.integer({ min: 1, max: 60 }), diffuse: hex, specular: hex }, { requiredKeys: ['count', 'diffuse'] });
const plan = fc.array(stripe, { maxLength: 8 });

/** Text with no leading or trailing space, not empty, of letters from all over Unicode. */
const name = (max: number) =>
  fc.string({ unit: 'grapheme', minLength: 1, maxLength: max }).filter((s) => s.trim() === s && s.length > 0 && s.length <= max);

const colourways = fc
  .uniqueArray(name(20), { minLength: 1, maxLength: 4, selector: (s) => s.toLowerCase() })
  .chain((names) =>
    fc.record({
      list: fc.tuple(...names.map((n) => fc.record({ name: fc.constant(n), warpDiffuse: hex, weftDiffuse: hex, warpColours: plan, weftColours: plan }))) as fc.Arbitrary<Colourway[]>,
      active: fc.integer({ min: 0, max: names.length - 1 }),
    }),
  );

const yarn = fc.record(
  Object.fromEntries([
    ...yarnNumberKeys.map((k) => {
      const spec = parameterSpecs[k] as NumberSpec;
      return [k, spec.integer ? fc.integer({ min: spec.min, max: spec.max }) : number(spec.min, spec.max)];
    }),
    ...yarnColourKeys.map((k) => [k, hex]),
  ]),
) as unknown as fc.Arbitrary<Yarn>;

const point = fc.tuple(number(-100, 100), number(-100, 100), number(-100, 100));

export const studioDocument = (maxThreads?: number): fc.Arbitrary<StudioDocument> =>
  fc.record({
    version: fc.constant(STUDIO_DOCUMENT_VERSION as 1),
    name: name(40),
    draft: draft(maxThreads),
    colourways,
    density: fc.record({ endsPerCm: number(DENSITY_PER_CM.min, DENSITY_PER_CM.max), picksPerCm: number(DENSITY_PER_CM.min, DENSITY_PER_CM.max) }),
    units: fc.constantFrom(...unitChoices),
    yarn,
    scene: fc.record({
      name: fc.constantFrom(...sceneChoices),
      lighting: fc.constantFrom(...lightingNames),
      keyAzimuthDeg: number(-360, 360),
      keyElevationDeg: number(-90, 90),
      background: fc.constantFrom(...backgroundNames),
      animate: fc.boolean(),
    }),
    wash: fc.record({ mode: fc.constantFrom(...washModes), seed: fc.nat(), strength: number(0, 1) }),
    view: fc.option(fc.record({ position: point, target: point }), { nil: null }),
    quality: fc.record({ aaMode: fc.constantFrom(...aaModes), footprintSlices: fc.constantFrom(...FOOTPRINT_SLICE_CHOICES), footprintFilter: fc.constantFrom(...FOOTPRINT_FILTER_CHOICES) }),
  });
