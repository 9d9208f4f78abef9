// The fabric model's single entry point: evaluateFabric(params, { uv, wi, wo }).
// Kang 2010 as extended by the seed paper (sections 3 and 4.2.1): weave lookup, alternating
// anisotropy, yarn geometry by normal perturbation, per-yarn colours and noise, yarn occlusion,
// all shaded with the Ashikhmin-Shirley BRDF.
//
// Frame: the cloth's local frame, x along u (the weft direction), y along v (the warp
// direction), z the surface normal. wi points to the light, wo to the viewer, both unit length.
import { D_AshikhminShirley, F_Schlick, Fd_AshikhminShirley, Fr_AshikhminShirley } from './brdf.ts';
import { hexToLinear } from './color.ts';
import type { FabricParams } from './params.ts';
import { buildWeaveTable, weaveLookup, type WeaveSample, type WeaveTable } from './weave.ts';
import { perturbedNormal, yarnBrightness, yarnOcclusion, yarnPerturbation } from './yarn.ts';
import { cross, dot, normalize, type Vec3 } from './vec3.ts';

/** Parameters turned into what shading needs: the weave table and linear colours. */
export interface PreparedFabric {
  params: FabricParams;
  table: WeaveTable;
  threadsPerUnit: [number, number];
  warpDiffuse: Vec3;
  warpSpecular: Vec3;
  weftDiffuse: Vec3;
  weftSpecular: Vec3;
}

const prepared = new WeakMap<FabricParams, PreparedFabric>();

/** Cached per parameter object: treat params as immutable once evaluated. */
export function prepareFabric(params: FabricParams): PreparedFabric {
  let p = prepared.get(params);
  if (!p) {
    p = {
      params,
      table: buildWeaveTable(params.pattern),
      threadsPerUnit: [params.threadsPerUnitU, params.threadsPerUnitV],
      warpDiffuse: hexToLinear(params.warpDiffuse),
      warpSpecular: hexToLinear(params.warpSpecular),
      weftDiffuse: hexToLinear(params.weftDiffuse),
      weftSpecular: hexToLinear(params.weftSpecular),
    };
    prepared.set(params, p);
  }
  return p;
}

export interface FabricQuery {
  uv: readonly [number, number];
  /** Unit vector towards the light, cloth frame. */
  wi: readonly [number, number, number];
  /** Unit vector towards the viewer, cloth frame. */
  wo: readonly [number, number, number];
}

/** The yarn's shading frame: T along the yarn (orthogonalised against N), B across, N up. */
export function yarnFrame(warpUp: boolean, N: Vec3): { T: Vec3; B: Vec3; N: Vec3 } {
  // Alternating anisotropy (seed section 3.3): a weft yarn's frame is the warp's rotated by 90
  // degrees about the normal, i.e. the exponents along and across trade places in the cloth frame.
  const t0: Vec3 = warpUp ? [0, 1, 0] : [1, 0, 0];
  const k = dot(t0, N);
  const T = normalize([t0[0] - k * N[0], t0[1] - k * N[1], t0[2] - k * N[2]]);
  return { T, B: cross(N, T), N };
}

/** The yarn's perturbed normal at a weave sample (eqs. 3-4). */
export function yarnNormal(params: FabricParams, s: WeaveSample): Vec3 {
  const [dx, dy] = yarnPerturbation(
    s.warpUp, s.alongCoord, s.sigmaAlong, s.sigmaAcross, s.floatLength,
    params.fibresPerYarn, params.fibreCurvature, params.yarnCurvature, params.fibreSlope, s.floatEndless ? 0 : params.yarnCrimp,
  );
  return perturbedNormal(dx, dy);
}

/**
 * BRDF of the yarn on top at a weave sample, for a given shading normal N (cloth frame), split
 * into its diffuse and specular factors per channel; both already include the yarn's noise and
 * the specular includes the yarn occlusion. Zero below the cloth or below N.
 */
export function yarnBrdf(f: PreparedFabric, s: WeaveSample, N: Vec3, wi: readonly number[], wo: readonly number[]): Vec3 {
  if (wi[2] <= 0 || wo[2] <= 0) return [0, 0, 0];
  const NoL = dot(N, wi);
  const NoV = dot(N, wo);
  if (NoL <= 0 || NoV <= 0) return [0, 0, 0];
  const p = f.params;
  const { T, B } = yarnFrame(s.warpUp, N);
  const H = normalize([wi[0] + wo[0], wi[1] + wo[1], wi[2] + wo[2]]);
  const NoH = dot(N, H);
  const HoL = dot(H, wi);
  const D = D_AshikhminShirley(NoH, dot(H, T), dot(H, B), p.exponentAlong, p.exponentAcross);
  const spec = Fr_AshikhminShirley(D, HoL, NoL, NoV) * F_Schlick(p.fresnelF0, HoL) * yarnOcclusion(N);
  const diff = Fd_AshikhminShirley(p.fresnelF0, NoL, NoV);
  const k = yarnBrightness(p.noiseAmount, s.yarnIndex, s.warpUp);
  const kd = s.warpUp ? f.warpDiffuse : f.weftDiffuse;
  const ks = s.warpUp ? f.warpSpecular : f.weftSpecular;
  return [
    (kd[0] * diff + ks[0] * spec) * k,
    (kd[1] * diff + ks[1] * spec) * k,
    (kd[2] * diff + ks[2] * spec) * k,
  ];
}

/** The fabric's BRDF f(wi, wo) at uv (no cosine): reciprocal in wi and wo. */
export function fabricBrdf(params: FabricParams, q: FabricQuery): Vec3 {
  const f = prepareFabric(params);
  const s = weaveLookup(f.table, f.threadsPerUnit, q.uv);
  return yarnBrdf(f, s, yarnNormal(params, s), q.wi, q.wo);
}

/**
 * Outgoing radiance factor for unit incident irradiance, cosine included:
 * f(wi, wo) * max(N.wi, 0) with N the perturbed yarn normal, linear RGB.
 */
export function evaluateFabric(params: FabricParams, q: FabricQuery): Vec3 {
  const f = prepareFabric(params);
  const s = weaveLookup(f.table, f.threadsPerUnit, q.uv);
  const N = yarnNormal(params, s);
  const r = yarnBrdf(f, s, N, q.wi, q.wo);
  const c = Math.max(dot(N, q.wi), 0);
  return [r[0] * c, r[1] * c, r[2] * c];
}
