/**
 * The draped-cloth test mesh: a square cloth laid over a cuboid standing on
 * the floor, built from a closed-form, deterministic, near-isometric mapping of
 * the flat cloth (s, t) to 3D. No DOM, no randomness: it runs in Node.
 *
 * The mapping, per region of the flat cloth (local first-quadrant coordinates
 * S = |s|, T = |t|, E = box half-size + clearance):
 *
 * - top (S <= e(T), T <= e(S)): flat at the box top plus a small clearance;
 * - sides (S > e(T), T <= E, and the mirror): the cloth wraps over the top edge
 *   on a quarter circle of radius r(T) (arc length preserved), then hangs
 *   straight down; r(T) tapers to 0 towards the corners so that the sides meet
 *   the corner cones along straight generators. Soft vertical folds are pushed
 *   outwards (never into the box) with an amplitude that grows towards the hem
 *   and vanishes near the corners;
 * - corners (S > E, T > E): an exact developable cone with its apex just
 *   outside the box's top corner. The flat quarter-plane around the apex (polar
 *   rho, phi) maps to apex + rho * g(phi), where g traces a petal-shaped loop of
 *   length pi/2 on the unit sphere around "straight down", so the map is an
 *   isometry and the cone joins the side sheets with a continuous tangent plane.
 *
 * The only departures from isometry are the fold displacements (a few percent
 * stretch across the folds near the hem), the tapering of the edge radius near
 * the corners, and a soft floor contact that keeps the lowest points (the corner
 * tips) just above y = 0.
 */
import * as THREE from 'three';

/** Physical set-up of the drape scene, in metres. */
export const drapeLayout = Object.freeze({
  /** Side of the square cloth. */
  clothSize: 1.6,
  /** Cuboid under the cloth: x extent, y extent (height), z extent. */
  boxWidth: 0.8,
  boxHeight: 0.45,
  boxDepth: 0.8,
  /** Gap kept between the cloth and the box faces. */
  clearance: 0.005,
  /** Lowest height any cloth vertex reaches (floor contact). */
  floorLift: 0.002,
});

/** Default grid: 150 x 126 vertices = 18,900 vertices, 37,250 triangles. */
export const DRAPE_DEFAULT_SEGMENTS_U = 149;
export const DRAPE_DEFAULT_SEGMENTS_V = 125;

export interface DrapeGeometryOptions {
  /** Quads along u (the weft, world x); vertices along u = segmentsU + 1. */
  segmentsU?: number;
  /** Quads along v (the warp, world -z); vertices along v = segmentsV + 1. */
  segmentsV?: number;
}

// ---------------------------------------------------------------------------
// Shape constants

const HALF_CLOTH = drapeLayout.clothSize / 2;
const HALF_BOX = drapeLayout.boxWidth / 2; // the box is square in plan
const CLEAR = drapeLayout.clearance;
/** Half-size of the flat top of the cloth, including the clearance. */
const E = HALF_BOX + CLEAR;
/** Height of the flat top of the cloth. */
const TOP_Y = drapeLayout.boxHeight + CLEAR;
/**
 * Radius of the wrap over the top edges. The arc is centred at
 * (E - R, TOP_Y - R) in the side's vertical plane; it clears the box's edge by
 * R - sqrt(2) (R - CLEAR) (2.1 mm here), which needs R < 3.41 CLEAR.
 */
const EDGE_RADIUS = 0.012;
/** Distance over which the edge radius tapers to 0 near each corner. */
const EDGE_TAPER = 0.12;
/** Fold amplitude at the hem, metres (outwards only). */
const FOLD_AMPLITUDE = 0.06;
/** Folds start this far (flat distance) below the start of the edge wrap. */
const FOLD_START = 0.02;
/** Relative spread of the fold lines between the top and the hem. */
const FOLD_FAN = 0.12;
/** Distance from the corner over which the folds fade out. */
const FOLD_TAPER = 0.14;
/** Soft floor contact: heights below floorLift + FLOOR_SOFT are eased. */
const FLOOR_SOFT = 0.006;

/** Per side: [wavelength (m), phase] for three sinusoids, weights below. */
const FOLD_WAVES: ReadonlyArray<ReadonlyArray<readonly [number, number]>> = [
  [[0.23, 0.7], [0.137, 2.1], [0.083, 4.4]],
  [[0.21, 3.9], [0.129, 0.4], [0.091, 1.7]],
  [[0.25, 5.2], [0.141, 3.3], [0.079, 0.9]],
  [[0.22, 1.8], [0.133, 5.7], [0.087, 2.9]],
];
const FOLD_WEIGHTS = [0.55, 0.3, 0.15] as const; // sum 1: f stays in [0, 1]

function smoothstep(edge0: number, edge1: number, x: number): number {
  const k = Math.min(1, Math.max(0, (x - edge0) / (edge1 - edge0)));
  return k * k * (3 - 2 * k);
}

/** Edge-wrap radius along a side, at distance T (>= 0) from its middle. */
function edgeRadius(T: number): number {
  return EDGE_RADIUS * smoothstep(E, E - EDGE_TAPER, T);
}

/** Flat-cloth distance from the middle at which the edge wrap starts. */
function wrapStart(T: number): number {
  return E - edgeRadius(T);
}

/** Fold profile in [0, 1] for one side, as a function of the signed coordinate along it. */
function foldProfile(side: number, along: number): number {
  const waves = FOLD_WAVES[side];
  let sum = 0;
  for (let k = 0; k < 3; k++) {
    const [lambda, phase] = waves[k];
    sum += FOLD_WEIGHTS[k] * Math.sin((2 * Math.PI * along) / lambda + phase);
  }
  return 0.5 + 0.5 * sum;
}

/** Outward fold displacement of a side sheet; d is the flat distance past the wrap start. */
function foldOffset(side: number, along: number, d: number): number {
  const hang = HALF_CLOTH - E; // flat length of the overhang
  const grow = Math.min(1, Math.max(0, (d - FOLD_START) / (hang - FOLD_START)));
  if (grow <= 0) return 0;
  const taper = smoothstep(E, E - FOLD_TAPER, Math.abs(along));
  // The fold lines fan out slightly towards the hem.
  const fanned = along * (1 + FOLD_FAN * grow);
  return FOLD_AMPLITUDE * Math.pow(grow, 1.1) * taper * foldProfile(side, fanned);
}

// ---------------------------------------------------------------------------
// Corner cone: a petal-shaped loop g(phi) on the unit sphere around -Y.

interface PetalTable {
  /** Cumulative arc length at each sample, normalised to end at pi/2. */
  length: Float64Array;
  /** Unit directions (local X, Y, Z) at each sample. */
  dir: Float64Array;
  /** Angular reach of the petal from the vertical, radians. */
  reach: number;
}

const PETAL_SAMPLES = 4096;
let petalTable: PetalTable | null = null;

/**
 * Samples the loop psi = R sin(2 theta) (angle from straight down) at azimuth
 * theta, from theta = pi/2 (local +Z, joining the +X side sheet, whose
 * along-side direction is +Z) to theta = 0 (local +X, joining the +Z side).
 */
function samplePetal(reach: number, length: Float64Array | null, dir: Float64Array | null): number {
  let total = 0;
  let px = 0;
  let py = -1;
  let pz = 0;
  for (let k = 0; k <= PETAL_SAMPLES; k++) {
    const theta = (Math.PI / 2) * (1 - k / PETAL_SAMPLES);
    const psi = reach * Math.sin(2 * theta);
    const sp = Math.sin(psi);
    const x = sp * Math.cos(theta);
    const y = -Math.cos(psi);
    const z = sp * Math.sin(theta);
    if (k > 0) total += Math.hypot(x - px, y - py, z - pz);
    if (length) length[k] = total;
    if (dir) {
      dir[3 * k] = x;
      dir[3 * k + 1] = y;
      dir[3 * k + 2] = z;
    }
    px = x;
    py = y;
    pz = z;
  }
  return total;
}

function getPetal(): PetalTable {
  if (petalTable) return petalTable;
  // The cone is isometric to the flat quarter-plane iff the loop is pi/2 long.
  let lo = 0.05;
  let hi = 1.4;
  for (let iter = 0; iter < 60; iter++) {
    const mid = 0.5 * (lo + hi);
    if (samplePetal(mid, null, null) < Math.PI / 2) lo = mid;
    else hi = mid;
  }
  const reach = 0.5 * (lo + hi);
  const length = new Float64Array(PETAL_SAMPLES + 1);
  const dir = new Float64Array(3 * (PETAL_SAMPLES + 1));
  const total = samplePetal(reach, length, dir);
  const scale = Math.PI / 2 / total;
  for (let k = 0; k <= PETAL_SAMPLES; k++) length[k] *= scale;
  petalTable = { length, dir, reach };
  return petalTable;
}

/** Unit generator direction of the corner cone at flat polar angle phi in [0, pi/2]. */
function coneDirection(phi: number, out: THREE.Vector3): THREE.Vector3 {
  const { length, dir } = getPetal();
  const target = Math.min(Math.PI / 2, Math.max(0, phi));
  let lo = 0;
  let hi = PETAL_SAMPLES;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (length[mid] <= target) lo = mid;
    else hi = mid;
  }
  const span = length[hi] - length[lo];
  const w = span > 0 ? (target - length[lo]) / span : 0;
  out.set(
    dir[3 * lo] + w * (dir[3 * hi] - dir[3 * lo]),
    dir[3 * lo + 1] + w * (dir[3 * hi + 1] - dir[3 * lo + 1]),
    dir[3 * lo + 2] + w * (dir[3 * hi + 2] - dir[3 * lo + 2]),
  );
  return out.normalize();
}

/** Angular reach of the corner cone from the vertical, radians (for tests and docs). */
export function drapeConeReach(): number {
  return getPetal().reach;
}

// ---------------------------------------------------------------------------
// The mapping

/**
 * Side sheet, in local coordinates: `d` is the flat distance outward from the
 * middle (>= 0), `T` the unsigned distance along the side from its middle.
 * Returns [outward offset, height].
 */
function sideProfile(D: number, T: number, out: [number, number]): [number, number] {
  const r = edgeRadius(T);
  const e = E - r;
  const d = D - e;
  if (d <= 0) {
    out[0] = D;
    out[1] = TOP_Y;
    return out;
  }
  const arc = 0.5 * Math.PI * r;
  if (d < arc) {
    const a = d / r;
    out[0] = e + r * Math.sin(a);
    out[1] = TOP_Y - r + r * Math.cos(a);
  } else {
    out[0] = E;
    out[1] = TOP_Y - r - (d - arc);
  }
  return out;
}

function softFloor(y: number): number {
  const knee = drapeLayout.floorLift + FLOOR_SOFT;
  if (y >= knee) return y;
  return drapeLayout.floorLift + FLOOR_SOFT * Math.exp((y - knee) / FLOOR_SOFT);
}

/**
 * Maps the flat cloth point (s, t) (metres, centred, s along u / world +x,
 * t along v / world -z) to its draped 3D position.
 */
export function drapePoint(s: number, t: number, out: THREE.Vector3): THREE.Vector3 {
  const sx = s < 0 ? -1 : 1;
  const st = t < 0 ? -1 : 1;
  const S = Math.abs(s);
  const T = Math.abs(t);
  let X: number;
  let Y: number;
  let Z: number;
  const prof: [number, number] = [0, 0];
  if (S > E && T > E) {
    // Corner cone.
    const du = S - E;
    const dv = T - E;
    const rho = Math.hypot(du, dv);
    const g = coneDirection(Math.atan2(dv, du), out);
    X = E + rho * g.x;
    Y = TOP_Y + rho * g.y;
    Z = E + rho * g.z;
  } else if (S > wrapStart(T) && T <= E) {
    // Side sheet facing local +X (world +-x); "along" runs with t.
    sideProfile(S, T, prof);
    const side = sx > 0 ? 0 : 1;
    X = prof[0] + foldOffset(side, t, S - wrapStart(T));
    Y = prof[1];
    Z = T;
  } else if (T > wrapStart(S) && S <= E) {
    // Side sheet facing local +Z (world -+z); "along" runs with s.
    sideProfile(T, S, prof);
    const side = st > 0 ? 2 : 3;
    X = S;
    Y = prof[1];
    Z = prof[0] + foldOffset(side, s, T - wrapStart(S));
  } else {
    X = S;
    Y = TOP_Y;
    Z = T;
  }
  return out.set(sx * X, softFloor(Y), -st * Z);
}

// ---------------------------------------------------------------------------
// Geometry

function checkSegments(name: string, n: number): number {
  if (!Number.isInteger(n) || n < 2 || n > 4096) {
    throw new RangeError(`createDrapeGeometry: ${name} must be an integer in [2, 4096], got ${n}`);
  }
  return n;
}

function buildDrapeGeometry(segmentsU: number, segmentsV: number): THREE.BufferGeometry {
  const nu = segmentsU + 1;
  const nv = segmentsV + 1;
  const count = nu * nv;
  const positions = new Float32Array(3 * count);
  const uvs = new Float32Array(2 * count);
  const p = new THREE.Vector3();
  const L = drapeLayout.clothSize;
  for (let j = 0; j < nv; j++) {
    const v = j / segmentsV;
    const t = -HALF_CLOTH + L * v;
    for (let i = 0; i < nu; i++) {
      const u = i / segmentsU;
      const s = -HALF_CLOTH + L * u;
      drapePoint(s, t, p);
      const k = j * nu + i;
      positions[3 * k] = p.x;
      positions[3 * k + 1] = p.y;
      positions[3 * k + 2] = p.z;
      uvs[2 * k] = u;
      uvs[2 * k + 1] = v;
    }
  }
  const index = new Uint32Array(6 * segmentsU * segmentsV);
  let w = 0;
  for (let j = 0; j < segmentsV; j++) {
    for (let i = 0; i < segmentsU; i++) {
      const a = j * nu + i;
      const b = a + 1;
      const c = a + nu;
      const d = c + 1;
      // Counter-clockwise in uv, so the front face is the outside of the drape.
      // Alternate the diagonal by quadrant so the tessellation is symmetric.
      const flip = i < segmentsU / 2 !== j < segmentsV / 2;
      if (flip) {
        index[w++] = a; index[w++] = b; index[w++] = c;
        index[w++] = b; index[w++] = d; index[w++] = c;
      } else {
        index[w++] = a; index[w++] = b; index[w++] = d;
        index[w++] = a; index[w++] = d; index[w++] = c;
      }
    }
  }
  const geometry = new THREE.BufferGeometry();
  geometry.setIndex(new THREE.BufferAttribute(index, 1));
  geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
  geometry.setAttribute('uv', new THREE.BufferAttribute(uvs, 2));
  geometry.computeVertexNormals();
  geometry.computeTangents();
  geometry.computeBoundingBox();
  geometry.computeBoundingSphere();
  geometry.name = 'drape';
  geometry.userData.metresPerUv = L;
  return geometry;
}

/**
 * Segment counts for a drape of about `triangles` triangles (2 per quad), with
 * the default grid's aspect (149 : 125), for benchmarks that subdivide it.
 */
export function drapeSegmentsForTriangles(triangles: number): Required<DrapeGeometryOptions> {
  if (!(triangles > 0) || !Number.isFinite(triangles)) {
    throw new RangeError(`drapeSegmentsForTriangles: bad triangle count ${triangles}`);
  }
  const aspect = DRAPE_DEFAULT_SEGMENTS_U / DRAPE_DEFAULT_SEGMENTS_V;
  const segmentsV = Math.min(4096, Math.max(2, Math.round(Math.sqrt(triangles / 2 / aspect))));
  const segmentsU = Math.min(4096, Math.max(2, Math.round(triangles / 2 / segmentsV)));
  return { segmentsU, segmentsV };
}

let cachedDrape: THREE.BufferGeometry | null = null;

/**
 * The draped cloth. The default resolution (150 x 126 vertices) is computed
 * once per module and cached; every call returns a fresh clone the caller owns
 * (dispose it freely). Other resolutions are computed on demand, same shape.
 */
export function createDrapeGeometry(opts: DrapeGeometryOptions = {}): THREE.BufferGeometry {
  const segmentsU = checkSegments('segmentsU', opts.segmentsU ?? DRAPE_DEFAULT_SEGMENTS_U);
  const segmentsV = checkSegments('segmentsV', opts.segmentsV ?? DRAPE_DEFAULT_SEGMENTS_V);
  if (segmentsU === DRAPE_DEFAULT_SEGMENTS_U && segmentsV === DRAPE_DEFAULT_SEGMENTS_V) {
    cachedDrape ??= buildDrapeGeometry(segmentsU, segmentsV);
    return cachedDrape.clone();
  }
  return buildDrapeGeometry(segmentsU, segmentsV);
}
