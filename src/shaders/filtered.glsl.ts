// GLSL twin of src/model/filtered.ts: the seed's LOD (eq. 5), its Algorithm 1, and Weft's
// analytic footprint prefilter. Same names and argument order; the pattern's summed-area table is
// an R32UI texture of (W + 1) x (H + 1) counts. Constants come from the TypeScript.
import {
  CELL_LEVEL_END,
  CELL_LEVEL_START,
  MAX_LOBE_RATIO,
  LOD_TEXELS_PER_CELL,
  NOISE_PREFIX_WIDTH,
  noisePrefixTable,
  PREFILTER_MAX_SAMPLES,
  PREFILTER_MIN_SAMPLES,
  PREFILTER_THRESHOLD_METRES,
} from '../model/filtered.ts';

const f = (x: number) => (Number.isInteger(x) ? x.toFixed(1) : String(x));


export const filteredGlsl = /* glsl */ `
#define LOD_TEXELS_PER_CELL ${f(LOD_TEXELS_PER_CELL)}
#define PREFILTER_MIN_SAMPLES ${PREFILTER_MIN_SAMPLES}
#define PREFILTER_MAX_SAMPLES ${PREFILTER_MAX_SAMPLES}
#define PREFILTER_THRESHOLD_METRES ${f(PREFILTER_THRESHOLD_METRES)}
#define CELL_LEVEL_START ${f(CELL_LEVEL_START)}
#define CELL_LEVEL_END ${f(CELL_LEVEL_END)}
#define MIN_OCCLUSION 0.1
#define MAX_LOBE_RATIO ${f(MAX_LOBE_RATIO)}
#define NOISE_PREFIX_WIDTH ${NOISE_PREFIX_WIDTH}
#define NOISE_PREFIX_TOTAL_WARP ${noisePrefixTable().totals[0].toPrecision(9)}
#define NOISE_PREFIX_TOTAL_WEFT ${noisePrefixTable().totals[1].toPrecision(9)}

// ---- the seed's LOD (section 4.1, eq. 5)

float lodLevel(vec2 threadsPerUnit, vec2 dUVdx, vec2 dUVdy) {
  float ax = length(dUVdx * threadsPerUnit);
  float ay = length(dUVdy * threadsPerUnit);
  return log2(max(max(ax, ay), 1e-30) * LOD_TEXELS_PER_CELL);
}

float lodAlpha(vec2 threadsPerUnit, vec2 dUVdx, vec2 dUVdy) {
  return clamp(lodLevel(threadsPerUnit, dUVdx, dUVdy), 0.0, 1.0);
}

float D_yarn(bool warpUp, vec3 N, vec3 H, float nu, float nv) {
  YarnFrame fr = yarnFrame(warpUp, N);
  return D_AshikhminShirley(dot(N, H), dot(H, fr.T), dot(H, fr.B), nu, nv);
}

vec3 yarnBrdfLod(FabricParams p, bool warpUp, vec3 Np, vec3 kd, vec3 ks, vec3 wi, vec3 wo, float alpha) {
  vec3 N = normalize(Np * (1.0 - alpha) + vec3(0.0, 0.0, alpha));
  vec3 H = normalize(wi + wo);
  float D = (1.0 - alpha) * D_yarn(warpUp, Np, H, p.exponentAlong, p.exponentAcross)
          + alpha * D_yarn(warpUp, vec3(0.0, 0.0, 1.0), H, p.exponentAlong, p.exponentAcross);
  return shadeYarnD(N, wi, wo, D, p.fresnelF0, kd, ks, N.z);
}

vec3 evaluateFabricLod(FabricParams p, highp usampler2D weave, vec2 uv, vec3 wi, vec3 wo, vec2 dUVdx, vec2 dUVdy) {
  WeaveSample s = weaveLookup(weave, p.threadsPerUnit, uv);
  float alpha = lodAlpha(p.threadsPerUnit, dUVdx, dUVdy);
  vec3 Np = yarnNormal(p, s);
  vec3 kd;
  vec3 ks;
  yarnColors(p, s, kd, ks);
  vec3 r = yarnBrdfLod(p, s.warpUp, Np, kd, ks, wi, wo, alpha);
  vec3 N = normalize(Np * (1.0 - alpha) + vec3(0.0, 0.0, alpha));
  return r * max(dot(N, wi), 0.0);
}

// ---- the seed's Algorithm 1

vec2 prefilterJitter(uint seed, int k) {
  uint base = seed * 0x9e3779b1u + uint(2 * k);
  uint a = hashU32(base);
  uint b = hashU32(base + 1u);
  return vec2(float(a >> 8), float(b >> 8)) / 16777216.0 - 0.5;
}

vec3 evaluateFabricPrefilter(FabricParams p, highp usampler2D weave, vec2 uv, vec3 wi, vec3 wo, vec2 dUVdx, vec2 dUVdy,
                             float viewDistance, uint seed, bool lod) {
  float threshold = PREFILTER_THRESHOLD_METRES / max(viewDistance, 1e-6);
  vec3 sum = lod ? evaluateFabricLod(p, weave, uv, wi, wo, dUVdx, dUVdy) : evaluateFabric(p, weave, uv, wi, wo);
  float count = 1.0;
  for (int k = 0; k < PREFILTER_MAX_SAMPLES - 1; k++) {
    vec3 last = sum / count;
    vec2 r = prefilterJitter(seed, k);
    vec2 u = uv + dUVdx * r.x + dUVdy * r.y;
    sum += lod ? evaluateFabricLod(p, weave, u, wi, wo, dUVdx, dUVdy) : evaluateFabric(p, weave, u, wi, wo);
    count += 1.0;
    if (count > float(PREFILTER_MIN_SAMPLES) && length(sum / count - last) < threshold) break;
  }
  return sum / count;
}

// ---- Weft's analytic prefilter

vec2 boxSawtooth(float t, float w) {
  if (w < 1e-4) return vec2(2.0 * fract(t) - 1.0, 0.0);
  float a = t - 0.5 * w;
  a -= floor(a);
  float b = a + w;
  float fa = fract(a);
  float fb = fract(b);
  float ga = 2.0 * fa - 1.0;
  float gb = 2.0 * fb - 1.0;
  float mean = ((fb * fb - fb) - (fa * fa - fa)) / w;
  float meanSq = ((floor(b) / 3.0 + (gb * gb * gb + 1.0) / 6.0) - (floor(a) / 3.0 + (ga * ga * ga + 1.0) / 6.0)) / w;
  return vec2(mean, max(meanSq - mean * mean, 0.0));
}

// The back's table is the face's complement: i * j cells minus the face's warp cells.
float weaveSatAt(highp usampler2D sat, int i, int j) {
  float warpCells = float(texelFetch(sat, ivec2(i, j), 0).x);
  return fabricBack ? float(i * j) - warpCells : warpCells;
}

float weaveIntegral(highp usampler2D sat, float W, float H, float x, float y) {
  int Wi = int(W);
  int Hi = int(H);
  float qx = floor(x / W);
  float qy = floor(y / H);
  float rx = x - qx * W;
  float ry = y - qy * H;
  int i = min(int(floor(rx)), Wi - 1);
  int j = min(int(floor(ry)), Hi - 1);
  float a = rx - float(i);
  float b = ry - float(j);
  float s00 = weaveSatAt(sat, i, j);
  float s10 = weaveSatAt(sat, i + 1, j);
  float s01 = weaveSatAt(sat, i, j + 1);
  float s11 = weaveSatAt(sat, i + 1, j + 1);
  float inner = s00 + a * (s10 - s00) + b * (s01 - s00) + a * b * (s11 - s10 - s01 + s00);
  float sW0 = weaveSatAt(sat, Wi, j);
  float sW1 = weaveSatAt(sat, Wi, j + 1);
  float s0H = weaveSatAt(sat, i, Hi);
  float s1H = weaveSatAt(sat, i + 1, Hi);
  float fullCols = sW0 + b * (sW1 - sW0);
  float fullRows = s0H + a * (s1H - s0H);
  return qx * qy * weaveSatAt(sat, Wi, Hi) + qx * fullCols + qy * fullRows + inner;
}

float warpCoverageInBox(highp usampler2D sat, float W, float H, float u0, float v0, float u1, float v1) {
  float du = max(u1 - u0, 1e-6);
  float dv = max(v1 - v0, 1e-6);
  float x0 = u0 - W * floor(u0 / W);
  float y0 = v0 - H * floor(v0 / H);
  float x1 = x0 + du;
  float y1 = y0 + dv;
  float c = (weaveIntegral(sat, W, H, x1, y1) - weaveIntegral(sat, W, H, x0, y1)
           - weaveIntegral(sat, W, H, x1, y0) + weaveIntegral(sat, W, H, x0, y0)) / (du * dv);
  return clamp(c, 0.0, 1.0);
}

// The running sums of the per-yarn noise (noisePrefixTable), an R32F texture NOISE_PREFIX_WIDTH wide,
// warp rows first.
float noisePrefix(highp sampler2D table, int k, bool warpUp) {
  int b = k + YARN_INDEX_BIAS;
  int r = b & (NOISE_PERIOD - 1);
  int q = (b >> NOISE_PERIOD_BITS) - (YARN_INDEX_BIAS >> NOISE_PERIOD_BITS);
  int t = (warpUp ? 0 : NOISE_PERIOD) + r;
  float sum = texelFetch(table, ivec2(t % NOISE_PREFIX_WIDTH, t / NOISE_PREFIX_WIDTH), 0).r;
  return float(q) * (warpUp ? NOISE_PREFIX_TOTAL_WARP : NOISE_PREFIX_TOTAL_WEFT) + sum;
}

float boxYarnBrightness(highp sampler2D table, float noiseAmount, float lo, float hi, bool warpUp) {
  float i0 = floor(lo);
  float i1 = floor(hi);
  if (i1 <= i0 || hi - lo <= 1e-6) return yarnBrightness(noiseAmount, int(i0), warpUp);
  float sum = (i0 + 1.0 - lo) * yarnNoise(int(i0), warpUp) + (hi - i1) * yarnNoise(int(i1), warpUp);
  if (i1 > i0 + 1.0) sum += noisePrefix(table, int(i1), warpUp) - noisePrefix(table, int(i0) + 1, warpUp) + 0.5 * (i1 - i0 - 1.0);
  return 1.0 - noiseAmount * sum / (hi - lo);
}

float widenExponent(float e, float variance) {
  return 1.0 / (1.0 / e + variance);
}

float meanOcclusion(float zMean, float variance) {
  return sqrt(max(zMean * zMean - variance, MIN_OCCLUSION * MIN_OCCLUSION));
}

struct FilteredYarn {
  float weight;
  bool warpUp;
  vec2 slope;
  float varAlong;
  float varAcross;
  float rampShare;
  float varRamp;
  float rampSlope;
  vec3 N;
  float nu;
  float nv;
  vec3 kd;
  vec3 ks;
  float occlusion;
};


#define MAX_FILTERED_YARNS 10

struct FilteredPixel {
  vec2 exponents;
  FilteredYarn yarns[MAX_FILTERED_YARNS];
  int yarnCount;
};

// The pixel being shaded: one global, filled by filteredPixel() and read by shadeFilteredPixel()
// and filteredMeans(). (The TypeScript returns and passes the object; GLSL would copy the whole
// array in and out of every call that took it as a value or inout parameter, which made the
// shader several times slower on SwiftShader.)
FilteredPixel filteredPx;

void takeEntry(FilteredYarn y) {
  if (y.weight > 0.0 && filteredPx.yarnCount < MAX_FILTERED_YARNS) {
    filteredPx.yarns[filteredPx.yarnCount] = y;
    filteredPx.yarnCount++;
  }
}

FilteredYarn filteredYarn(FabricParams p, highp usampler2D weave, vec2 uv, float bu, float bv, float weight) {
  FilteredYarn o;
  WeaveSample s = weaveLookup(weave, p.threadsPerUnit, uv);
  float bA = s.warpUp ? bv : bu;
  float bX = s.warpUp ? bu : bv;
  float phase = p.fibresPerYarn * (s.alongCoord - p.fibreSlope * s.sigmaAcross);
  vec2 saw = boxSawtooth(phase, p.fibresPerYarn * (bA + 2.0 * abs(p.fibreSlope) * bX));
  float x = 0.5 * (s.sigmaAcross + 1.0);
  float lo = max(0.0, x - 0.5 * bX);
  float hi = min(1.0, x + 0.5 * bX);
  float sigmaMean = lo + hi - 1.0;
  float sigmaVar = (2.0 * (hi - lo)) * (2.0 * (hi - lo)) / 12.0;
  float crimp = s.floatEndless ? 0.0 : p.yarnCrimp;
  float crimpMean = crimpSlope(s.sigmaAlong, s.floatLength, crimp);
  float inRamp = crimpMean != 0.0 ? 1.0 : 0.0;
  float cr = 2.0 * crimp * min(bA, 0.5);
  float crimpVar = inRamp * cr * cr / 12.0;
  float alongMean = p.fibreCurvature * saw.x + crimpMean;
  float alongVar = p.fibreCurvature * p.fibreCurvature * saw.y + crimpVar;
  float acrossMean = p.yarnCurvature * sigmaMean;
  float acrossVar = p.yarnCurvature * p.yarnCurvature * sigmaVar;
  o.weight = weight;
  o.warpUp = s.warpUp;
  o.slope = s.warpUp ? vec2(acrossMean, alongMean) : vec2(alongMean, acrossMean);
  o.varAlong = alongVar;
  o.varAcross = acrossVar;
  o.rampShare = 0.0;
  o.varRamp = alongVar;
  o.rampSlope = 0.0;
  o.N = perturbedNormal(o.slope.x, o.slope.y);
  o.nu = widenExponent(p.exponentAlong, alongVar);
  o.nv = widenExponent(p.exponentAcross, acrossVar);
  yarnColors(p, s, o.kd, o.ks);
  o.occlusion = meanOcclusion(o.N.z, alongVar + acrossVar);
  return o;
}

vec2 footprintBox(vec2 threadsPerUnit, vec2 dUVdx, vec2 dUVdy) {
  return vec2(length(vec2(dUVdx.x, dUVdy.x)), length(vec2(dUVdx.y, dUVdy.y))) * threadsPerUnit;
}

// (share, slope, variance) of the crimp ramps of the yarns crossing a strip at [x0, x1] of their cells.
vec3 stripRamp(FabricParams p, highp sampler2D crimpEnds, ivec2 patternSize, bool crossingWarp, int line, float x0, float x1) {
  int W = patternSize.x;
  int H = patternSize.y;
  int slot = crossingWarp ? W + ((line % H) + H) % H : ((line % W) + W) % W;
  float xc = 0.5 * (x0 + x1);
  vec2 ends = texelFetch(crimpEnds, ivec2(slot, fabricBack ? 1 : 0), 0).rg;
  float c = p.yarnCrimp;
  float w = 2.0 * c * (x1 - x0);
  return vec3(xc < 0.5 ? ends.x : ends.y, c * (2.0 * xc - 1.0), w * w / 12.0);
}

// ramp.x < 0: the type's symmetric mixture (crimpRampShare)
FilteredYarn stripYarn(FabricParams p, bool warpUp, bool resolved, float acrossLo, float acrossHi, float brightness, float weight, vec3 ramp) {
  FilteredYarn o;
  float fibreVar = p.fibreCurvature * p.fibreCurvature / 3.0;
  bool given = ramp.x >= 0.0;
  vec2 typeShares = fabricBack ? p.crimpRampShareBack : p.crimpRampShare;
  float rampShare = given ? ramp.x : (warpUp ? typeShares.x : typeShares.y);
  float rampVar = fibreVar + (given ? ramp.z : p.yarnCrimp * p.yarnCrimp / 3.0);
  float acrossMean = 0.0;
  float acrossVar = p.yarnCurvature * p.yarnCurvature / 3.0;
  if (resolved) {
    float i = floor(0.5 * (acrossLo + acrossHi));
    float lo = acrossLo - i;
    float hi = acrossHi - i;
    acrossMean = p.yarnCurvature * (lo + hi - 1.0);
    acrossVar = p.yarnCurvature * p.yarnCurvature * (2.0 * (hi - lo)) * (2.0 * (hi - lo)) / 12.0;
  }
  o.weight = weight;
  o.warpUp = warpUp;
  o.slope = warpUp ? vec2(acrossMean, 0.0) : vec2(0.0, acrossMean);
  o.varAlong = fibreVar;
  o.varAcross = acrossVar;
  o.rampShare = rampShare;
  o.varRamp = rampVar;
  o.rampSlope = given ? ramp.y : 0.0;
  o.N = perturbedNormal(o.slope.x, o.slope.y);
  o.nu = widenExponent(p.exponentAlong, fibreVar);
  o.nv = widenExponent(p.exponentAcross, acrossVar);
  o.kd = (warpUp ? p.warpDiffuse : p.weftDiffuse) * brightness;
  o.ks = (warpUp ? p.warpSpecular : p.weftSpecular) * brightness;
  o.occlusion = meanOcclusion(o.N.z, (1.0 - rampShare) * fibreVar + rampShare * rampVar + acrossVar);
  return o;
}

// Entry e of the strip level (strip e / 2; e even: the yarn running along it, odd: the yarns
// crossing it), weight 0 where absent. coverage is the strip's warp coverage.
FilteredYarn stripEntry(FabricParams p, highp sampler2D noiseSums, highp sampler2D crimpEnds, ivec2 size,
                        vec4 box, bool shortIsU, float weight, float a, float b, float lo, float hi, float coverage, bool own) {
  FilteredYarn y;
  y.weight = 0.0;
  if (b <= a) return y;
  float w = weight * (hi > lo ? (b - a) / (hi - lo) : 1.0);
  bool resolvedWarp = shortIsU;
  float line = floor(0.5 * (a + b));
  float ownShare = resolvedWarp ? coverage : 1.0 - coverage;
  if (own) {
    if (ownShare <= 0.0) return y;
    return stripYarn(p, resolvedWarp, true, a, b, yarnBrightness(p.noiseAmount, int(line), resolvedWarp), w * ownShare, vec3(-1.0));
  }
  if (ownShare >= 1.0) return y;
  float other = shortIsU
    ? boxYarnBrightness(noiseSums, p.noiseAmount, box.y, box.w, false)
    : boxYarnBrightness(noiseSums, p.noiseAmount, box.x, box.z, true);
  vec3 ramp = stripRamp(p, crimpEnds, size, !resolvedWarp, int(line), a - line, b - line);
  return stripYarn(p, !resolvedWarp, false, 0.0, 0.0, other, w * (1.0 - ownShare), ramp);
}

// Cell (i0 + di, j0 + dj) of the yarn level, weight 0 when the box misses it.
FilteredYarn yarnLevelCell(FabricParams p, highp usampler2D weave, vec2 tpu, float U0, float V0, float bu, float bv,
                           float di, float dj, float level) {
  float ulo = max(U0, floor(U0) + di);
  float uhi = min(U0 + bu, floor(U0) + di + 1.0);
  float vlo = max(V0, floor(V0) + dj);
  float vhi = min(V0 + bv, floor(V0) + dj + 1.0);
  float ou = uhi - ulo;
  float ov = vhi - vlo;
  FilteredYarn y;
  y.weight = 0.0;
  if (ou <= 0.0 || ov <= 0.0) return y;
  float weight = bu > 0.0 && bv > 0.0 ? (ou * ov) / (bu * bv) : 1.0;
  return filteredYarn(p, weave, vec2(0.5 * (ulo + uhi), 0.5 * (vlo + vhi)) / tpu, ou, ov, level * weight);
}

void filteredPixel(FabricParams p, highp usampler2D weave, highp usampler2D sat, highp sampler2D noiseSums, highp sampler2D crimpEnds, vec2 uv, vec2 dUVdx, vec2 dUVdy) {
  vec2 tpu = p.threadsPerUnit;
  vec2 box = footprintBox(tpu, dUVdx, dUVdy);
  float bu = box.x;
  float bv = box.y;
  float betaLong = smoothstep(CELL_LEVEL_START, CELL_LEVEL_END, max(bu, bv));
  float betaShort = smoothstep(CELL_LEVEL_START, CELL_LEVEL_END, min(bu, bv));
  float beta = betaLong * betaShort;
  float stripWeight = betaLong * (1.0 - betaShort);
  filteredPx.exponents = vec2(p.exponentAlong, p.exponentAcross);
  filteredPx.yarnCount = 0;
  float U = uv.x * tpu.x;
  float V = uv.y * tpu.y;
  float U0 = U - 0.5 * bu;
  float V0 = V - 0.5 * bv;
  vec4 fp = vec4(U0, V0, U + 0.5 * bu, V + 0.5 * bv);
  ivec2 size = weaveRepeat(weave);
  // What the strip and cell levels share between their entries: the strips' extents and the
  // coverages (36 texel fetches each), only where the levels have weight.
  bool shortIsU = bu <= bv;
  float lo = shortIsU ? fp.x : fp.y;
  float hi = shortIsU ? fp.z : fp.w;
  float cut = floor(hi);
  bool twoStrips = cut > lo && cut < hi;
  vec2 stripCoverage = vec2(0.0);
  if (stripWeight > 0.0) {
    float b0 = twoStrips ? cut : hi;
    stripCoverage.x = shortIsU
      ? warpCoverageInBox(sat, float(size.x), float(size.y), lo, fp.y, b0, fp.w)
      : warpCoverageInBox(sat, float(size.x), float(size.y), fp.x, lo, fp.z, b0);
    if (twoStrips) {
      stripCoverage.y = shortIsU
        ? warpCoverageInBox(sat, float(size.x), float(size.y), cut, fp.y, hi, fp.w)
        : warpCoverageInBox(sat, float(size.x), float(size.y), fp.x, cut, fp.z, hi);
    }
  }
  float cellCoverage = 0.0;
  if (beta > 0.0) cellCoverage = warpCoverageInBox(sat, float(size.x), float(size.y), fp.x, fp.y, fp.z, fp.w);
  if (betaLong < 1.0) {
    if (bu > 0.0 && bv > 0.0) {
      for (int k = 0; k < 4; k++) takeEntry(yarnLevelCell(p, weave, tpu, U0, V0, bu, bv, float(k & 1), float(k >> 1), 1.0 - betaLong));
    } else {
      takeEntry(filteredYarn(p, weave, uv, 0.0, 0.0, 1.0 - betaLong));
    }
  }
  if (stripWeight > 0.0) {
    for (int n = 0; n < 2; n++) {
      if (n == 1 && !twoStrips) break;
      float a = n == 0 ? lo : cut;
      float b = (n == 0 && twoStrips) ? cut : hi;
      float c = n == 0 ? stripCoverage.x : stripCoverage.y;
      takeEntry(stripEntry(p, noiseSums, crimpEnds, size, fp, shortIsU, stripWeight, a, b, lo, hi, c, true));
      takeEntry(stripEntry(p, noiseSums, crimpEnds, size, fp, shortIsU, stripWeight, a, b, lo, hi, c, false));
    }
  }
  if (beta > 0.0) {
    if (cellCoverage > 0.0) takeEntry(stripYarn(p, true, false, 0.0, 0.0, boxYarnBrightness(noiseSums, p.noiseAmount, fp.x, fp.z, true), beta * cellCoverage, vec3(-1.0)));
    if (cellCoverage < 1.0) takeEntry(stripYarn(p, false, false, 0.0, 0.0, boxYarnBrightness(noiseSums, p.noiseAmount, fp.y, fp.w, false), beta * (1.0 - cellCoverage), vec3(-1.0)));
  }
}

// The entries' weighted means of normal, colours and occlusion (for image-based light).
void filteredMeans(out vec3 N, out vec3 kd, out vec3 ks, out float occlusion) {
  N = vec3(0.0);
  kd = vec3(0.0);
  ks = vec3(0.0);
  occlusion = 0.0;
  for (int k = 0; k < MAX_FILTERED_YARNS; k++) {
    if (k >= filteredPx.yarnCount) break;
    float w = filteredPx.yarns[k].weight;
    N += w * filteredPx.yarns[k].N;
    kd += w * filteredPx.yarns[k].kd;
    ks += w * filteredPx.yarns[k].ks;
    occlusion += w * filteredPx.yarns[k].occlusion;
  }
  N = normalize(N);
}

float erfcApprox(float x) {
  float t = 1.0 / (1.0 + 0.3275911 * x);
  return ((((1.061405429 * t - 1.453152027) * t + 1.421413741) * t - 0.284496736) * t + 0.254829592) * t * exp(-x * x);
}

float normalMass(float a, float b) {
  const float k = 0.70710678;
  if (a >= 0.0) return 0.5 * (erfcApprox(a * k) - erfcApprox(b * k));
  if (b <= 0.0) return 0.5 * (erfcApprox(-b * k) - erfcApprox(-a * k));
  return 1.0 - 0.5 * (erfcApprox(-a * k) + erfcApprox(b * k));
}

// (ratio, offset)
vec2 uniformLobe(float x, float sigma2, float h) {
  if (h <= 1e-6) return vec2(1.0, 0.0);
  float sigma = sqrt(sigma2);
  float a = (-h - x) / sigma;
  float b = (h - x) / sigma;
  float Z = normalMass(a, b);
  float w = sigma2 + h * h / 3.0;
  float g = exp(-0.5 * x * x / w) / sqrt(6.28318531 * w);
  float ratio = min(Z / (2.0 * h) / max(g, 1e-30), MAX_LOBE_RATIO);
  float offset = Z > 1e-9 ? x + sigma * (exp(-0.5 * a * a) - exp(-0.5 * b * b)) / (2.50662827 * Z) : x;
  return vec2(ratio, clamp(offset, -h, h));
}

vec3 spreadNormal(bool warpUp, bool across, float t, float other) {
  return warpUp == across ? perturbedNormal(t, other) : perturbedNormal(other, t);
}

// (t0, t1, 1) or (0, 0, 0) when nothing is left
vec3 clipToHorizon(bool warpUp, bool across, float other, float m, float h, vec3 wi, vec3 wo) {
  float t0 = m - h;
  float t1 = m + h;
  for (int k = 0; k < 2; k++) {
    vec3 w = k == 0 ? wi : wo;
    float d0 = dot(spreadNormal(warpUp, across, t0, other), w);
    float d1 = dot(spreadNormal(warpUp, across, t1, other), w);
    if (d0 <= 0.0 && d1 <= 0.0) return vec3(0.0);
    if (d0 < 0.0) t0 += (t1 - t0) * (d0 / (d0 - d1));
    else if (d1 < 0.0) t1 = t0 + (t1 - t0) * (d0 / (d0 - d1));
  }
  return vec3(t0, t1, 1.0);
}

float diffuseValue(bool warpUp, float t, float along, vec3 wi, vec3 wo, float F0) {
  vec3 n = spreadNormal(warpUp, true, t, along);
  float NoL = dot(n, wi);
  float NoV = dot(n, wo);
  return NoL > 0.0 && NoV > 0.0 ? Fd_AshikhminShirley(F0, NoL, NoV) * NoL : 0.0;
}

float diffuseAcross(bool warpUp, float along, float m, float h, vec3 wi, vec3 wo, float F0) {
  if (h <= 0.0) return diffuseValue(warpUp, m, along, wi, wo, F0);
  vec3 range = clipToHorizon(warpUp, true, along, m, h, wi, wo);
  if (range.z == 0.0) return 0.0;
  float c = 0.5 * (range.x + range.y);
  float r = 0.5 * (range.y - range.x) * 0.57735027;
  return 0.25 * (diffuseValue(warpUp, c - r, along, wi, wo, F0) + diffuseValue(warpUp, c + r, along, wi, wo, F0)) * (range.y - range.x) / h;
}

bool spreadSeesBoth(bool warpUp, float mA, float hA, float mX, float hX, vec3 wi, vec3 wo) {
  float A = abs(mA) + hA;
  float X = abs(mX) + hX;
  float bx = warpUp ? X : A;
  float by = warpUp ? A : X;
  float r2 = bx * bx + by * by;
  if (r2 >= 1.0) return false;
  float zMin = sqrt(1.0 - r2);
  return zMin * wi.z - bx * abs(wi.x) - by * abs(wi.y) > 0.0 && zMin * wo.z - bx * abs(wo.x) - by * abs(wo.y) > 0.0;
}

float diffuseSpread(bool warpUp, float mA, float hA, float mX, float hX, vec3 wi, vec3 wo, float F0) {
  if (spreadSeesBoth(warpUp, mA, hA, mX, hX, wi, wo)) {
    float rA = hA * 0.57735027;
    float rX = hX * 0.57735027;
    return 0.25 * (diffuseValue(warpUp, mX - rX, mA - rA, wi, wo, F0) + diffuseValue(warpUp, mX + rX, mA - rA, wi, wo, F0)
                 + diffuseValue(warpUp, mX - rX, mA + rA, wi, wo, F0) + diffuseValue(warpUp, mX + rX, mA + rA, wi, wo, F0));
  }
  if (hA <= 0.0) return diffuseAcross(warpUp, mA, mX, hX, wi, wo, F0);
  vec3 range = clipToHorizon(warpUp, false, mX, mA, hA, wi, wo);
  if (range.z == 0.0) return 0.0;
  float c = 0.5 * (range.x + range.y);
  float r = 0.5 * (range.y - range.x) * 0.57735027;
  return 0.25 * (diffuseAcross(warpUp, c - r, mX, hX, wi, wo, F0) + diffuseAcross(warpUp, c + r, mX, hX, wi, wo, F0)) * (range.y - range.x) / hA;
}

float specularFiltered(bool warpUp, vec2 slope, float varAlong, float varAcross, vec3 wi, vec3 wo,
                       float nu, float nv, float F0, float occlusion, float exponentAlong, float exponentAcross) {
  vec3 N = perturbedNormal(slope.x, slope.y);
  vec3 H = normalize(wi + wo);
  float NoH = dot(N, H);
  if (NoH <= 0.0) return 0.0;
  YarnFrame fr = yarnFrame(warpUp, N);
  float HoT = dot(H, fr.T);
  float HoB = dot(H, fr.B);
  vec2 lT = uniformLobe(HoT / NoH, 1.0 / exponentAlong, sqrt(3.0 * varAlong));
  vec2 lB = uniformLobe(HoB / NoH, 1.0 / exponentAcross, sqrt(3.0 * varAcross));
  float D = D_AshikhminShirley(NoH, HoT, HoB, nu, nv) * lT.x * lB.x;
  vec3 Nh = normalize(N + lT.y * fr.T + lB.y * fr.B);
  return shadeYarnD(Nh, wi, wo, D, F0, vec3(0.0), vec3(1.0), occlusion).x * max(dot(Nh, wi), 0.0);
}

float diffuseFiltered(bool warpUp, vec2 slope, float varAlong, float varAcross, vec3 wi, vec3 wo, float F0) {
  float mA = warpUp ? slope.y : slope.x;
  float mX = warpUp ? slope.x : slope.y;
  return diffuseSpread(warpUp, mA, sqrt(3.0 * varAlong), mX, sqrt(3.0 * varAcross), wi, wo, F0);
}

vec3 shadeEntry(FilteredYarn y, vec2 exponents, float F0, vec3 wi, vec3 wo) {
  if (wi.z <= 0.0 || wo.z <= 0.0) return vec3(0.0);
  float eA = exponents.x;
  float eX = exponents.y;
  float r = y.rampShare;
  float spec = 0.0;
  if (r < 1.0) spec += (1.0 - r) * specularFiltered(y.warpUp, y.slope, y.varAlong, y.varAcross, wi, wo, y.nu, y.nv, F0, y.occlusion, eA, eX);
  vec2 rs = y.warpUp ? vec2(y.slope.x, y.slope.y + y.rampSlope) : vec2(y.slope.x + y.rampSlope, y.slope.y);
  if (r > 0.0) spec += r * specularFiltered(y.warpUp, rs, y.varRamp, y.varAcross, wi, wo, widenExponent(eA, y.varRamp), y.nv, F0, y.occlusion, eA, eX);
  float diff = y.rampSlope == 0.0
    ? diffuseFiltered(y.warpUp, y.slope, (1.0 - r) * y.varAlong + r * y.varRamp, y.varAcross, wi, wo, F0)
    : (1.0 - r) * diffuseFiltered(y.warpUp, y.slope, y.varAlong, y.varAcross, wi, wo, F0) + r * diffuseFiltered(y.warpUp, rs, y.varRamp, y.varAcross, wi, wo, F0);
  return y.kd * diff + y.ks * spec;
}

vec3 shadeFilteredPixel(float F0, vec3 wi, vec3 wo) {
  vec3 o = vec3(0.0);
  for (int k = 0; k < MAX_FILTERED_YARNS; k++) {
    if (k >= filteredPx.yarnCount) break;
    o += filteredPx.yarns[k].weight * shadeEntry(filteredPx.yarns[k], filteredPx.exponents, F0, wi, wo);
  }
  return o;
}

vec3 evaluateFabricFiltered(FabricParams p, highp usampler2D weave, highp usampler2D sat, highp sampler2D noiseSums, highp sampler2D crimpEnds, vec2 uv, vec3 wi, vec3 wo, vec2 dUVdx, vec2 dUVdy) {
  filteredPixel(p, weave, sat, noiseSums, crimpEnds, uv, dUVdx, dUVdy);
  return shadeFilteredPixel(p.fresnelF0, wi, wo);
}
`;
