// GLSL twin of src/model/filtered.ts: the seed's LOD (eq. 5), its Algorithm 1, and Weft's
// analytic footprint prefilter. Same names and argument order; the pattern's summed-area table is
// an RGBA32UI texture packed for the integral's corners (packWeaveSat). Constants come from the
// TypeScript.
import {
  CELL_LEVEL_END,
  CELL_LEVEL_START,
  STRIP_ASPECT_FULL,
  STRIP_ASPECT_START,
  YARN_SPAN_END,
  YARN_SPAN_START,
  MAX_CELLS_SPANNED,
  MAX_FILTERED_LOBES,
  MAX_LOBE_RATIO,
  LOD_TEXELS_PER_CELL,
  NOISE_PREFIX_WIDTH,
  noisePrefixTable,
  PREFILTER_MAX_SAMPLES,
  PREFILTER_MIN_SAMPLES,
  PREFILTER_THRESHOLD_METRES,
  SHEAR_END,
  SHEAR_SLICES,
  SHEAR_START,
  SLICE_SIDE_BLEND,
} from '../model/filtered.ts';

const f = (x: number) => (Number.isInteger(x) ? x.toFixed(1) : String(x));


export const filteredGlsl = /* glsl */ `
#define LOD_TEXELS_PER_CELL ${f(LOD_TEXELS_PER_CELL)}
#define PREFILTER_MIN_SAMPLES ${PREFILTER_MIN_SAMPLES}
#define PREFILTER_MAX_SAMPLES ${PREFILTER_MAX_SAMPLES}
#define PREFILTER_THRESHOLD_METRES ${f(PREFILTER_THRESHOLD_METRES)}
#define CELL_LEVEL_START ${f(CELL_LEVEL_START)}
#define CELL_LEVEL_END ${f(CELL_LEVEL_END)}
#define STRIP_ASPECT_START ${f(STRIP_ASPECT_START)}
#define STRIP_ASPECT_FULL ${f(STRIP_ASPECT_FULL)}
#define YARN_SPAN_START ${f(YARN_SPAN_START)}
#define YARN_SPAN_END ${f(YARN_SPAN_END)}
// The material's footprintSlices (1: no slicing).
#ifndef WEFT_SHEAR_SLICES
#define WEFT_SHEAR_SLICES ${SHEAR_SLICES}
#endif
#define SHEAR_START ${f(SHEAR_START)}
#define SHEAR_END ${f(SHEAR_END)}
#define SLICE_SIDE_BLEND ${f(SLICE_SIDE_BLEND)}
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

// The summed-area table comes packed (packWeaveSat): two texel fetches a corner, and S(W, H),
// which every corner of a box shares, fetched once by warpCoverageInBox. The back's table
// (fabricBack) is the face's complement, S_back(i, j) = i j - S(i, j), taken here per entry.
float weaveIntegral(highp usampler2D sat, float W, float H, float total, float x, float y) {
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
  vec4 s = vec4(texelFetch(sat, ivec2(i, j), 0));
  vec4 e = vec4(texelFetch(sat, ivec2(i, Hi + j), 0));
  if (fabricBack) {
    float fi = float(i);
    float fj = float(j);
    s = vec4(fi * fj, (fi + 1.0) * fj, fi * (fj + 1.0), (fi + 1.0) * (fj + 1.0)) - s;
    e = vec4(W * fj, W * (fj + 1.0), fi * H, (fi + 1.0) * H) - e;
  }
  float inner = s.x + a * (s.y - s.x) + b * (s.z - s.x) + a * b * (s.w - s.y - s.z + s.x);
  float fullCols = e.x + b * (e.y - e.x);
  float fullRows = e.z + a * (e.w - e.z);
  return qx * qy * total + qx * fullCols + qy * fullRows + inner;
}

float warpCoverageInBox(highp usampler2D sat, float W, float H, float u0, float v0, float u1, float v1) {
  float du = max(u1 - u0, 1e-6);
  float dv = max(v1 - v0, 1e-6);
  float x0 = u0 - W * floor(u0 / W);
  float y0 = v0 - H * floor(v0 / H);
  float x1 = x0 + du;
  float y1 = y0 + dv;
  float total = float(texelFetch(sat, ivec2(0, 2 * int(H)), 0).x);
  if (fabricBack) total = W * H - total;
  float c = (weaveIntegral(sat, W, H, total, x1, y1) - weaveIntegral(sat, W, H, total, x0, y1)
           - weaveIntegral(sat, W, H, total, x1, y0) + weaveIntegral(sat, W, H, total, x0, y0)) / (du * dv);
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

float spreadExponent(float sigma2, float h) {
  return 1.0 / (sigma2 + h * h / 3.0);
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
  // The noise's brightness: the entry's colours are its type's times it (the model's kd and ks;
  // the pixel's type colours are filteredPx's).
  float brightness;
  float occlusion;
};

// One distribution of normals of an entry for the specular (its flat part or its crimp ramps),
// and one for the diffuse, with everything that does not depend on the light (entryLobes), in as
// few floats as it takes: each float of a lobe written to the lists and read back by the lights
// costs (on SwiftShader 4 more floats a specular lobe made the analytic pixel 12-15 % slower).
// weight: the lobe's share times the brightness (and the occlusion), positive for a warp lobe,
// negative for a weft one: the colours are the pixel's type colours (filteredPx), which every
// entry's are times its brightness. The exponents follow from the half-widths h (along, across;
// spreadExponent).
struct FilteredLobe {
  vec3 N;
  vec2 h;
  float weight;
};

struct FilteredDiffuse {
  vec2 slope;
  vec2 h;
  float weight;
};

// A mode with fewer lobes a pixel (the baked mode's BAKED_MAX_LOBES) sizes the lists to them:
// shorter lists made its pixel a fifth cheaper on SwiftShader.
#ifdef WEFT_MAX_LOBES
#define MAX_FILTERED_LOBES WEFT_MAX_LOBES
#else
#define MAX_FILTERED_LOBES ${MAX_FILTERED_LOBES}
#endif
#define MAX_CELLS_SPANNED ${MAX_CELLS_SPANNED}

struct FilteredPixel {
  vec2 exponents;
  vec3 warpKd;
  vec3 weftKd;
  vec3 warpKs;
  vec3 weftKs;
  FilteredLobe lobes[MAX_FILTERED_LOBES];
  int lobeCount;
  FilteredDiffuse diffuse[MAX_FILTERED_LOBES];
  int diffuseCount;
  vec3 meanN;
  vec3 meanKd;
  vec3 meanKs;
  float meanOcclusion;
};

// The pixel being shaded: one global, filled by filteredPixel() and read by shadeFilteredPixel()
// and filteredMeans(). (The TypeScript returns and passes the object; GLSL would copy the whole
// array in and out of every call that took it as a value or inout parameter, which made the
// shader several times slower on SwiftShader.) It holds the entries' lobes, not the entries, the
// specular and the diffuse ones apart: the light loops then run one specular or one diffuse per
// iteration, as many iterations as the quad's busiest pixel has lobes (a CPU rasteriser runs a
// loop while any of its lanes needs it, but every statement of a branch whatever its lanes
// decide), and an entry's ramp lobe, which has no diffuse of its own (entryLobes), costs no diffuse.
FilteredPixel filteredPx;

void pushLobe(bool warpUp, vec3 N, float hAlong, float hAcross, float weight) {
  if (filteredPx.lobeCount < MAX_FILTERED_LOBES) {
    int k = filteredPx.lobeCount;
    filteredPx.lobes[k].N = N;
    filteredPx.lobes[k].h = vec2(hAlong, hAcross);
    filteredPx.lobes[k].weight = warpUp ? weight : -weight;
    filteredPx.lobeCount++;
  }
}

void pushDiffuse(bool warpUp, vec2 slope, float hAlong, float hAcross, float weight) {
  if (filteredPx.diffuseCount < MAX_FILTERED_LOBES) {
    int k = filteredPx.diffuseCount;
    filteredPx.diffuse[k].slope = slope;
    filteredPx.diffuse[k].h = vec2(hAlong, hAcross);
    filteredPx.diffuse[k].weight = warpUp ? weight : -weight;
    filteredPx.diffuseCount++;
  }
}

// The entry's lobes (entryLobes): the weights, the shares and the occlusion folded into the
// colours, the half-widths of the spreads taken, once per pixel.
void takeEntry(FilteredYarn y) {
  if (y.weight > 0.0) {
    float r = y.rampShare;
    vec2 rs = y.warpUp ? vec2(y.slope.x, y.slope.y + y.rampSlope) : vec2(y.slope.x + y.rampSlope, y.slope.y);
    vec3 rampN = perturbedNormal(rs.x, rs.y);
    // The mean normal of the flat part and the ramps.
    filteredPx.meanN += y.weight * ((1.0 - r) * y.N + r * rampN);
    float b = y.weight * y.brightness;
    filteredPx.meanKd += b * (y.warpUp ? filteredPx.warpKd : filteredPx.weftKd);
    filteredPx.meanKs += b * (y.warpUp ? filteredPx.warpKs : filteredPx.weftKs);
    filteredPx.meanOcclusion += y.weight * y.occlusion;
    float hFlat = sqrt(3.0 * y.varAlong);
    float hRamp = sqrt(3.0 * y.varRamp);
    float hAcross = sqrt(3.0 * y.varAcross);
    if (r < 1.0) pushLobe(y.warpUp, y.N, hFlat, hAcross, b * (1.0 - r) * y.occlusion);
    if (r > 0.0) pushLobe(y.warpUp, rampN, hRamp, hAcross, b * r * y.occlusion);
    // One diffuse for the flat part and the ramps: their mixture's mean slope and spread.
    float m = y.rampSlope;
    float hDiffuse = sqrt(3.0 * ((1.0 - r) * y.varAlong + r * y.varRamp + r * (1.0 - r) * m * m));
    vec2 ds = y.warpUp ? vec2(y.slope.x, y.slope.y + r * m) : vec2(y.slope.x + r * m, y.slope.y);
    pushDiffuse(y.warpUp, ds, hDiffuse, hAcross, b);
  }
}

// crimpOverRange: (share on the ramps, their mean slope, its variance) over [t0, t1] of a float L long.
vec3 crimpOverRange(float t0, float t1, float L, float c) {
  float lo = max(min(t0, t1), 0.0);
  float hi = min(max(t0, t1), L);
  float x = clamp(0.5 * (t0 + t1), 0.0, L);
  float pointSlope = crimpSlope(2.0 * x / L - 1.0, L, c);
  vec3 point = pointSlope != 0.0 ? vec3(1.0, pointSlope, 0.0) : vec3(0.0);
  // The ramps: [0, 1/2] with slope c (2 t - 1), [L - 1/2, L] with c (2 t - 2 L + 1).
  vec2 p0 = vec2(0.0, max(L - 0.5, 0.5 * L));
  vec2 p1 = vec2(min(0.5, 0.5 * L), L);
  vec2 b = vec2(-c, c * (1.0 - 2.0 * L));
  vec2 a = max(vec2(lo), p0);
  vec2 z = min(vec2(hi), p1);
  vec2 l = max(z - a, 0.0);
  vec2 mean = c * (a + z) + b;
  float len = l.x + l.y;
  float m1 = dot(l, mean);
  float m2 = dot(l, mean * mean + (2.0 * c * l) * (2.0 * c * l) / 12.0);
  float m = m1 / max(len, 1e-30);
  vec3 range = len > 0.0 ? vec3(len / (hi - lo), m, max(m2 / len - m * m, 0.0)) : vec3(0.0);
  return c == 0.0 ? vec3(0.0) : (hi - lo > 1e-9 ? range : point);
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
  // The crimp over the box's extent along the float: a mixture of the flat middle and the ramps.
  float crimp = s.floatEndless ? 0.0 : p.yarnCrimp;
  float t = 0.5 * (s.sigmaAlong + 1.0) * s.floatLength;
  vec3 ramp = crimpOverRange(t - 0.5 * bA, t + 0.5 * bA, s.floatLength, crimp);
  float fibreMean = p.fibreCurvature * saw.x;
  float fibreVar = p.fibreCurvature * p.fibreCurvature * saw.y;
  float acrossMean = p.yarnCurvature * sigmaMean;
  float acrossVar = p.yarnCurvature * p.yarnCurvature * sigmaVar;
  o.weight = weight;
  o.warpUp = s.warpUp;
  o.slope = s.warpUp ? vec2(acrossMean, fibreMean) : vec2(fibreMean, acrossMean);
  o.varAlong = fibreVar;
  o.varAcross = acrossVar;
  o.rampShare = ramp.x;
  o.varRamp = fibreVar + ramp.z;
  o.rampSlope = ramp.y;
  o.N = perturbedNormal(o.slope.x, o.slope.y);
  o.brightness = yarnBrightness(p.noiseAmount, s.yarnIndex, s.warpUp);
  vec3 rampN = s.warpUp ? perturbedNormal(o.slope.x, o.slope.y + ramp.y) : perturbedNormal(o.slope.x + ramp.y, o.slope.y);
  o.occlusion = meanOcclusion((1.0 - ramp.x) * o.N.z + ramp.x * rampN.z, fibreVar + ramp.x * ramp.z + acrossVar);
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

// ramp.x < 0: the type's crimp mixture (crimpRampShare), its ramps' slopes the box's sawtooth
// along the yarn. saws: boxSaws, (mean, variance) along u in .xy and along v in .zw.
FilteredYarn stripYarn(FabricParams p, bool warpUp, bool resolved, float acrossLo, float acrossHi, float brightness, float weight, vec4 saws, vec3 ramp) {
  FilteredYarn o;
  float fibreVar = p.fibreCurvature * p.fibreCurvature / 3.0;
  bool given = ramp.x >= 0.0;
  vec2 sawAcross = warpUp ? saws.xy : saws.zw;
  vec2 sawAlong = warpUp ? saws.zw : saws.xy;
  vec2 typeShares = fabricBack ? p.crimpRampShareBack : p.crimpRampShare;
  float rampShare = given ? ramp.x : (warpUp ? typeShares.x : typeShares.y);
  float rampVar = fibreVar + (given ? ramp.z : p.yarnCrimp * p.yarnCrimp * sawAlong.y);
  float acrossMean = p.yarnCurvature * sawAcross.x;
  float acrossVar = p.yarnCurvature * p.yarnCurvature * sawAcross.y;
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
  o.rampSlope = given ? ramp.y : p.yarnCrimp * sawAlong.x;
  o.N = perturbedNormal(o.slope.x, o.slope.y);
  o.brightness = brightness;
  o.occlusion = meanOcclusion(o.N.z, (1.0 - rampShare) * fibreVar + rampShare * rampVar + acrossVar);
  return o;
}

float stripAspect(float su, float sv) {
  float lo = min(su, sv);
  return lo > 0.0 ? smoothstep(STRIP_ASPECT_START, STRIP_ASPECT_FULL, max(su, sv) / lo) : 1.0;
}

// outer: the slices' bounding box (u0, v0, u1, v1) in cells.
float yarnSpanShare(vec4 outer) {
  return 1.0 - smoothstep(YARN_SPAN_START, YARN_SPAN_END, max(outer.z - outer.x, outer.w - outer.y));
}

// The footprint's slicing (footprintSlicing): its sides in cells, the spread, slices per side,
// the weight of slicing across a, and the virtual slices [first, end).
struct FootprintSlicing {
  vec2 a;
  vec2 b;
  float spread;
  int count;
  float weightA;
  int first;
  int end;
};

FootprintSlicing footprintSlicing(vec2 threadsPerUnit, vec2 dUVdx, vec2 dUVdy) {
  FootprintSlicing o;
  o.a = dUVdx * threadsPerUnit;
  o.b = dUVdy * threadsPerUnit;
  float A = o.a.x * o.a.x + o.b.x * o.b.x;
  float B = o.a.y * o.a.y + o.b.y * o.b.y;
  float C = o.a.x * o.a.y + o.b.x * o.b.y;
  float rho = A > 0.0 && B > 0.0 ? min(abs(C) / sqrt(A * B), 1.0) : 0.0;
  o.spread = WEFT_SHEAR_SLICES > 1 ? smoothstep(SHEAR_START, SHEAR_END, rho) : 0.0;
  o.count = o.spread > 0.0 ? WEFT_SHEAR_SLICES : 1;
  float ca = abs(o.a.x * o.a.y);
  float cb = abs(o.b.x * o.b.y);
  float shareB = ca + cb > 0.0 ? cb / (ca + cb) : 0.0;
  o.weightA = o.spread > 0.0 ? 1.0 - smoothstep(0.5 - SLICE_SIDE_BLEND, 0.5 + SLICE_SIDE_BLEND, shareB) : 1.0;
  o.first = o.weightA > 0.0 ? 0 : o.count;
  o.end = o.weightA < 1.0 ? 2 * o.count : o.count;
  return o;
}

// Virtual slice s (footprintSlice): its centre's offset in cells in .xy, its box in .zw; its weight.
vec4 footprintSlice(FootprintSlicing sl, int s, out float weight) {
  bool acrossA = s < sl.count;
  int k = acrossA ? s : s - sl.count;
  float n = float(sl.count);
  float t = sl.count > 1 ? (float(k) + 0.5) / n - 0.5 : 0.0;
  float h = 1.0 - sl.spread * (n - 1.0) / n;
  vec2 cut = acrossA ? sl.a : sl.b;
  float ha = acrossA ? h : 1.0;
  float hb = acrossA ? 1.0 : h;
  weight = (acrossA ? sl.weightA : 1.0 - sl.weightA) / n;
  return vec4(t * sl.spread * cut, length(vec2(ha * sl.a.x, hb * sl.b.x)), length(vec2(ha * sl.a.y, hb * sl.b.y)));
}

// SawMixture.saws(): boxSaws from moments m (mean and mean square along u in .xy, along v in
// .zw) summed with total weight w.
vec4 sawMixture(vec4 m, float w) {
  vec4 a = m / max(w, 1e-30);
  return vec4(a.x, max(a.y - a.x * a.x, 0.0), a.z, max(a.w - a.z * a.z, 0.0));
}

// footprintSliceBoxes' slice s as a box in cells, [u0, v0, u1, v1], and its weight.
vec4 footprintSliceBox(FootprintSlicing sl, vec2 centre, int s, out float weight) {
  vec4 k = footprintSlice(sl, s, weight);
  vec2 c = centre + k.xy;
  return vec4(c - 0.5 * k.zw, c + 0.5 * k.zw);
}

float rangeShare(float a0, float a1, float b0, float b1) {
  float inside = a0 >= b0 && a0 < b1 ? 1.0 : 0.0;
  return a1 > a0 ? max(min(a1, b1) - max(a0, b0), 0.0) / (a1 - a0) : inside;
}

// cellsSpanned: cells that [lo, hi] overlaps, 1 to MAX_CELLS_SPANNED.
int cellsSpanned(float lo, float hi) {
  float i0 = floor(lo);
  int n = 1;
  for (int k = 1; k < MAX_CELLS_SPANNED; k++) n += hi > i0 + float(k) ? 1 : 0;
  return n;
}

// sliceParts: the slices' parts in a region as one box. A part's share (returned) and its box.
float slicePart(vec4 sb, float sw, vec4 region, out vec4 part) {
  vec2 lo = max(sb.xy, region.xy);
  part = vec4(lo, max(min(sb.zw, region.zw), lo));
  return sw * rangeShare(sb.x, sb.z, region.x, region.z) * rangeShare(sb.y, sb.w, region.y, region.w);
}

// The parts' moments about the region's corner (cells from the origin would cancel in float32):
// (share x centre, share x (centre^2 + size^2 / 12)) along u in .xy and v in .zw.
vec4 partMoments(vec4 part, float share, vec4 region) {
  vec2 c = 0.5 * (part.xy + part.zw) - region.xy;
  vec2 d = part.zw - part.xy;
  return share * vec4(c.x, c.x * c.x + d.x * d.x / 12.0, c.y, c.y * c.y + d.y * d.y / 12.0);
}

// The box of the moments m of parts of total share w, kept within the region.
vec4 partsBox(vec4 m, float w, vec4 region) {
  vec4 a = m / max(w, 1e-30);
  vec2 mean = a.xz;
  vec2 extent = region.zw - region.xy;
  vec2 size = min(sqrt(12.0 * max(a.yw - mean * mean, 0.0)), extent);
  vec2 c = region.xy + min(max(mean, 0.5 * size), extent - 0.5 * size);
  return vec4(c - 0.5 * size, c + 0.5 * size);
}

// The share of the slices in a region (sliceParts' weight).
float slicesIn(FootprintSlicing sl, vec2 centre, vec4 region) {
  float w = 0.0;
  for (int s = sl.first; s < 2 * WEFT_SHEAR_SLICES; s++) {
    float sw;
    vec4 part;
    w += slicePart(footprintSliceBox(sl, centre, s, sw), sw, region, part);
    if (s + 1 >= sl.end) break;
  }
  return w;
}

// The pixel with no entries yet (the analytic and the baked modes fill it).
void clearFilteredPixel(FabricParams p) {
  filteredPx.exponents = vec2(p.exponentAlong, p.exponentAcross);
  filteredPx.lobeCount = 0;
  filteredPx.diffuseCount = 0;
  filteredPx.warpKd = p.warpDiffuse;
  filteredPx.weftKd = p.weftDiffuse;
  filteredPx.warpKs = p.warpSpecular;
  filteredPx.weftKs = p.weftSpecular;
  filteredPx.meanN = vec3(0.0);
  filteredPx.meanKd = vec3(0.0);
  filteredPx.meanKs = vec3(0.0);
  filteredPx.meanOcclusion = 0.0;
}

void filteredPixel(FabricParams p, highp usampler2D weave, highp usampler2D sat, highp sampler2D noiseSums, highp sampler2D crimpEnds, vec2 uv, vec2 dUVdx, vec2 dUVdy) {
  vec2 tpu = p.threadsPerUnit;
  FootprintSlicing sl = footprintSlicing(tpu, dUVdx, dUVdy);
  clearFilteredPixel(p);
  ivec2 size = weaveRepeat(weave);
  float W = float(size.x);
  float H = float(size.y);
  vec2 box = footprintBox(tpu, dUVdx, dUVdy);
  vec2 centre = uv * tpu;
  vec4 fp = vec4(centre - 0.5 * box, centre + 0.5 * box);
  // Every loop over the slices is an inner loop with no entry in it: an entry written to the
  // pixel's lists costs far more than a slice's arithmetic. The levels: each slice's, weighted;
  // the slices' bounding box.
  float yarnLevel = 0.0;
  float stripWeight = 0.0;
  float cellWeight = 0.0;
  vec4 outer = vec4(1e30, 1e30, -1e30, -1e30);
  for (int s = sl.first; s < 2 * WEFT_SHEAR_SLICES; s++) {
    float sw;
    vec4 sb = footprintSliceBox(sl, centre, s, sw);
    vec2 d = sb.zw - sb.xy;
    float bL = smoothstep(CELL_LEVEL_START, CELL_LEVEL_END, max(d.x, d.y));
    float bS = smoothstep(CELL_LEVEL_START, CELL_LEVEL_END, min(d.x, d.y));
    yarnLevel += sw * (1.0 - bL);
    stripWeight += sw * bL * (1.0 - bS);
    cellWeight += sw * bL * bS;
    outer = vec4(min(outer.xy, sb.xy), max(outer.zw, sb.zw));
    if (s + 1 >= sl.end) break;
  }
  // The yarn level takes the strips' weight while the slices' bounding box is small enough for
  // its cells; the rest fades into the cell level where the box is square.
  float aspect = stripAspect(box.x, box.y);
  float toYarns = yarnSpanShare(outer);
  yarnLevel += toYarns * stripWeight;
  cellWeight += (1.0 - aspect) * (1.0 - toYarns) * stripWeight;
  stripWeight *= aspect * (1.0 - toYarns);
  // Every level is a loop with as many iterations as it has cells, strips or slices at this pixel,
  // 0 where it has no weight: a CPU rasteriser's quad runs a loop body as often as its busiest
  // lane needs (at least once) but both sides of every branch, so a level behind an if would cost
  // everywhere.
  // Yarn level: the cells the slices overlap, each the slices' parts in it as one box.
  bool sized = box.x > 0.0 && box.y > 0.0;
  vec2 ij0 = floor(outer.xy);
  int cols = cellsSpanned(outer.x, outer.z);
  int rows = cellsSpanned(outer.y, outer.w);
  int cells = yarnLevel > 0.0 ? (sized ? cols * rows : 1) : 0;
  float inside = slicesIn(sl, centre, vec4(outer.xy, min(outer.zw, ij0 + vec2(float(cols), float(rows)))));
  for (int k = 0; k < cells; k++) {
    vec2 cij = ij0 + vec2(float(k % cols), float(k / cols));
    vec4 region = vec4(max(outer.xy, cij), min(outer.zw, cij + 1.0));
    float w = 0.0;
    vec4 m = vec4(0.0);
    for (int s = sl.first; s < 2 * WEFT_SHEAR_SLICES; s++) {
      float sw;
      vec4 part;
      float share = slicePart(footprintSliceBox(sl, centre, s, sw), sw, region, part);
      w += share;
      m += partMoments(part, share, region);
      if (s + 1 >= sl.end) break;
    }
    vec4 cb = partsBox(m, w, region);
    vec2 at = sized ? 0.5 * (cb.xy + cb.zw) / tpu : uv;
    vec2 extent = sized ? cb.zw - cb.xy : vec2(0.0);
    takeEntry(filteredYarn(p, weave, at, extent.x, extent.y, yarnLevel * (sized ? w / max(inside, 1e-30) : 1.0)));
  }
  // Strip level: the slices' bounding box cut at the cell boundaries on the short axis into at
  // most MAX_STRIPS strips; each strip's share, warp coverage (9 texel fetches a part) and parts'
  // box from the slices' parts in it. A strip gives two entries, the yarn type resolved along
  // the short axis and the other type.
  bool shortIsU = box.x <= box.y;
  float lo = shortIsU ? outer.x : outer.y;
  float hi = shortIsU ? outer.z : outer.w;
  int strips = stripWeight > 0.0 ? cellsSpanned(lo, hi) : 0;
  // The strips' other type: the noise of its yarns along the strip.
  float other = shortIsU ? boxYarnBrightness(noiseSums, p.noiseAmount, outer.y, outer.w, false) : boxYarnBrightness(noiseSums, p.noiseAmount, outer.x, outer.z, true);
  for (int n = 0; n < strips; n++) {
    float a = n == 0 ? lo : floor(lo) + float(n);
    float b = n + 1 == strips ? hi : floor(lo) + float(n + 1);
    vec4 region = shortIsU ? vec4(a, outer.y, b, outer.w) : vec4(outer.x, a, outer.z, b);
    float w = 0.0;
    vec4 m = vec4(0.0);
    float warpSum = 0.0;
    for (int s = sl.first; s < 2 * WEFT_SHEAR_SLICES; s++) {
      float sw;
      vec4 part;
      float share = slicePart(footprintSliceBox(sl, centre, s, sw), sw, region, part);
      w += share;
      m += partMoments(part, share, region);
      warpSum += share * warpCoverageInBox(sat, W, H, part.x, part.y, part.z, part.w);
      if (s + 1 >= sl.end) break;
    }
    vec4 pb = partsBox(m, w, region);
    vec4 saws = vec4(boxSawtooth(0.5 * (pb.x + pb.z), pb.z - pb.x), boxSawtooth(0.5 * (pb.y + pb.w), pb.w - pb.y));
    float coverage = warpSum / max(w, 1e-30);
    float ownShare = shortIsU ? coverage : 1.0 - coverage;
    float line = floor(0.5 * (a + b));
    float own = yarnBrightness(p.noiseAmount, int(line), shortIsU);
    vec3 ramp = stripRamp(p, crimpEnds, size, !shortIsU, int(line), a - line, b - line);
    takeEntry(stripYarn(p, shortIsU, true, shortIsU ? pb.x : pb.y, shortIsU ? pb.z : pb.w, own, stripWeight * w * ownShare, saws, vec3(-1.0)));
    takeEntry(stripYarn(p, !shortIsU, false, 0.0, 0.0, other, stripWeight * w * (1.0 - ownShare), saws, ramp));
  }
  // Cell level: warp and weft in their exact proportions over each slice, with the slice's end
  // yarns' sawtooth moments along u (.xy) and v (.zw) (SawMixture), one entry a type.
  float warpW = 0.0;
  vec4 warpM = vec4(0.0);
  float weftW = 0.0;
  vec4 weftM = vec4(0.0);
  int cellSlices = cellWeight > 0.0 ? 2 * WEFT_SHEAR_SLICES : 0;
  for (int s = sl.first; s < cellSlices; s++) {
    float sw;
    vec4 sb = footprintSliceBox(sl, centre, s, sw);
    float coverage = warpCoverageInBox(sat, W, H, sb.x, sb.y, sb.z, sb.w);
    vec2 sawU = boxSawtooth(0.5 * (sb.x + sb.z), sb.z - sb.x);
    vec2 sawV = boxSawtooth(0.5 * (sb.y + sb.w), sb.w - sb.y);
    vec4 m = vec4(sawU.x, sawU.y + sawU.x * sawU.x, sawV.x, sawV.y + sawV.x * sawV.x);
    float w = sw * cellWeight;
    warpW += w * coverage;
    warpM += w * coverage * m;
    weftW += w * (1.0 - coverage);
    weftM += w * (1.0 - coverage) * m;
    if (s + 1 >= sl.end) break;
  }
  // The noise of the yarns under the whole footprint (warp ends along u, weft picks along v).
  float warpBrightness = boxYarnBrightness(noiseSums, p.noiseAmount, fp.x, fp.z, true);
  float weftBrightness = boxYarnBrightness(noiseSums, p.noiseAmount, fp.y, fp.w, false);
  takeEntry(stripYarn(p, true, false, 0.0, 0.0, warpBrightness, warpW, sawMixture(warpM, warpW), vec3(-1.0)));
  takeEntry(stripYarn(p, false, false, 0.0, 0.0, weftBrightness, weftW, sawMixture(weftM, weftW), vec3(-1.0)));
}

// The entries' weighted means of normal, colours and occlusion (for image-based light).
void filteredMeans(out vec3 N, out vec3 kd, out vec3 ks, out float occlusion) {
  N = normalize(filteredPx.meanN);
  kd = filteredPx.meanKd;
  ks = filteredPx.meanKs;
  occlusion = filteredPx.meanOcclusion;
}

// erfc(x) exp(x^2): A&S 7.1.26's polynomial, its exponential left to the caller, who shares it.
float erfcPoly(float x) {
  float t = 1.0 / (1.0 + 0.3275911 * x);
  return ((((1.061405429 * t - 1.453152027) * t + 1.421413741) * t - 0.284496736) * t + 0.254829592) * t;
}

float erfcApprox(float x) {
  return erfcPoly(x) * exp(-x * x);
}

// normalMass with ea = exp(-a^2 / 2), eb = exp(-b^2 / 2) given: two erfc, on the tails.
float normalMassExp(float a, float b, float ea, float eb) {
  const float k = 0.70710678;
  float Ea = erfcPoly(abs(a) * k) * ea;
  float Eb = erfcPoly(abs(b) * k) * eb;
  return a >= 0.0 ? 0.5 * (Ea - Eb) : (b <= 0.0 ? 0.5 * (Eb - Ea) : 1.0 - 0.5 * (Ea + Eb));
}

float normalMass(float a, float b) {
  return normalMassExp(a, b, exp(-0.5 * a * a), exp(-0.5 * b * b));
}

// (ratio, offset)
vec2 uniformLobe(float x, float sigma2, float h) {
  float sigma = sqrt(sigma2);
  float a = (-h - x) / sigma;
  float b = (h - x) / sigma;
  float ea = exp(-0.5 * a * a);
  float eb = exp(-0.5 * b * b);
  float Z = normalMassExp(a, b, ea, eb);
  float w = sigma2 + h * h / 3.0;
  float g = exp(-0.5 * x * x / w) / sqrt(6.28318531 * w);
  float ratio = min(Z / (2.0 * h) / max(g, 1e-30), MAX_LOBE_RATIO);
  float offset = Z > 1e-9 ? x + sigma * (ea - eb) / (2.50662827 * Z) : x;
  return h <= 1e-6 ? vec2(1.0, 0.0) : vec2(ratio, clamp(offset, -h, h));
}

// The arguments are swapped, not the calls chosen: a shader would evaluate both calls.
vec3 spreadNormal(bool warpUp, bool across, float t, float other) {
  bool xIsT = warpUp == across;
  return perturbedNormal(xIsT ? t : other, xIsT ? other : t);
}

// (t0, t1, 1) or (0, 0, 0) when nothing is left. The wi clip moves at most one end, so the wo
// test reuses the other end's normal.
vec3 clipToHorizon(bool warpUp, bool across, float other, float m, float h, vec3 wi, vec3 wo) {
  float t0 = m - h;
  float t1 = m + h;
  vec3 n0 = spreadNormal(warpUp, across, t0, other);
  vec3 n1 = spreadNormal(warpUp, across, t1, other);
  float d0 = dot(n0, wi);
  float d1 = dot(n1, wi);
  bool seen = d0 > 0.0 || d1 > 0.0;
  bool move0 = d0 < 0.0;
  bool move1 = !move0 && d1 < 0.0;
  float s = d0 / (d0 - d1);
  float tm = t0 + (t1 - t0) * s;
  t0 = move0 ? tm : t0;
  t1 = move1 ? tm : t1;
  vec3 nm = spreadNormal(warpUp, across, tm, other);
  d0 = dot(move0 ? nm : n0, wo);
  d1 = dot(move1 ? nm : n1, wo);
  seen = seen && (d0 > 0.0 || d1 > 0.0);
  s = d0 / (d0 - d1);
  tm = t0 + (t1 - t0) * s;
  t0 = d0 < 0.0 ? tm : t0;
  t1 = d0 >= 0.0 && d1 < 0.0 ? tm : t1;
  return seen ? vec3(t0, t1, 1.0) : vec3(0.0);
}

float diffuseValue(bool warpUp, float t, float along, vec3 wi, vec3 wo, float F0) {
  vec3 n = spreadNormal(warpUp, true, t, along);
  float NoL = dot(n, wi);
  float NoV = dot(n, wo);
  return NoL > 0.0 && NoV > 0.0 ? Fd_AshikhminShirley(F0, NoL, NoV) * NoL : 0.0;
}

float diffuseAcross(bool warpUp, float along, float m, float h, vec3 wi, vec3 wo, float F0) {
  vec3 range = clipToHorizon(warpUp, true, along, m, h, wi, wo);
  float c = 0.5 * (range.x + range.y);
  float r = 0.5 * (range.y - range.x) * 0.57735027;
  float share = h > 0.0 ? (range.y - range.x) / h : 2.0;
  float v = 0.25 * (diffuseValue(warpUp, c - r, along, wi, wo, F0) + diffuseValue(warpUp, c + r, along, wi, wo, F0)) * share;
  return range.z == 0.0 ? 0.0 : v;
}

float diffuseSpread(bool warpUp, float mA, float hA, float mX, float hX, vec3 wi, vec3 wo, float F0) {
  vec3 range = clipToHorizon(warpUp, false, mX, mA, hA, wi, wo);
  range = range.z == 0.0 ? vec3(mA - hA, mA + hA, 1.0) : range;
  float c = 0.5 * (range.x + range.y);
  float r = 0.5 * (range.y - range.x) * 0.57735027;
  float share = hA > 0.0 ? (range.y - range.x) / hA : 2.0;
  return 0.25 * (diffuseAcross(warpUp, c - r, mX, hX, wi, wo, F0) + diffuseAcross(warpUp, c + r, mX, hX, wi, wo, F0)) * share;
}

float specularFiltered(bool warpUp, vec3 N, vec3 H, float hAlong, float hAcross, vec2 sigma2, vec3 wi, vec3 wo) {
  float NoH = dot(N, H);
  YarnFrame fr = yarnFrame(warpUp, N);
  float HoT = dot(H, fr.T);
  float HoB = dot(H, fr.B);
  vec2 lT = uniformLobe(HoT / NoH, sigma2.x, hAlong);
  vec2 lB = uniformLobe(HoB / NoH, sigma2.y, hAcross);
  float D = D_AshikhminShirley(NoH, HoT, HoB, spreadExponent(sigma2.x, hAlong), spreadExponent(sigma2.y, hAcross)) * lT.x * lB.x;
  vec3 Nh = normalize(N + lT.y * fr.T + lB.y * fr.B);
  float NoL = dot(Nh, wi);
  float NoV = dot(Nh, wo);
  return NoH > 0.0 && NoL > 0.0 && NoV > 0.0 ? D / max(NoL, NoV) * NoL : 0.0;
}

float diffuseFiltered(bool warpUp, vec2 slope, float hAlong, float hAcross, vec3 wi, vec3 wo, float F0) {
  float mA = warpUp ? slope.y : slope.x;
  float mX = warpUp ? slope.x : slope.y;
  return diffuseSpread(warpUp, mA, hAlong, mX, hAcross, wi, wo, F0);
}

vec3 shadeFilteredPixel(float F0, vec3 wi, vec3 wo) {
  // What every lobe shares under this light: H, and Fresnel over A&S's 4 H.L.
  vec3 H = normalize(wi + wo);
  float HoL = dot(H, wi);
  float specScale = F_Schlick(F0, HoL) / (4.0 * max(HoL, 1e-6));
  vec2 sigma2 = 1.0 / filteredPx.exponents;
  // The lobes' weights summed per type, specular in .x, diffuse in .y; the type colours at the end.
  vec2 warpSum = vec2(0.0);
  vec2 weftSum = vec2(0.0);
  // shadeLobe's two halves, each in its loop over its own list. Each loop is written so that its
  // body runs n times, not n + 1 (the exit is tested after it).
  int n = filteredPx.lobeCount;
  for (int k = 0; k < MAX_FILTERED_LOBES; k++) {
    FilteredLobe l = filteredPx.lobes[k];
    bool warpUp = l.weight >= 0.0;
    float spec = specularFiltered(warpUp, l.N, H, l.h.x, l.h.y, sigma2, wi, wo) * abs(l.weight);
    spec = k < n ? spec : 0.0;
    warpSum.x += warpUp ? spec : 0.0;
    weftSum.x += warpUp ? 0.0 : spec;
    if (k + 1 >= n) break;
  }
  n = filteredPx.diffuseCount;
  for (int k = 0; k < MAX_FILTERED_LOBES; k++) {
    FilteredDiffuse d = filteredPx.diffuse[k];
    bool warpUp = d.weight >= 0.0;
    float diff = diffuseFiltered(warpUp, d.slope, d.h.x, d.h.y, wi, wo, F0) * abs(d.weight);
    diff = k < n ? diff : 0.0;
    warpSum.y += warpUp ? diff : 0.0;
    weftSum.y += warpUp ? 0.0 : diff;
    if (k + 1 >= n) break;
  }
  vec3 o = specScale * (warpSum.x * filteredPx.warpKs + weftSum.x * filteredPx.weftKs)
         + warpSum.y * filteredPx.warpKd + weftSum.y * filteredPx.weftKd;
  return wi.z <= 0.0 || wo.z <= 0.0 ? vec3(0.0) : o;
}

vec3 evaluateFabricFiltered(FabricParams p, highp usampler2D weave, highp usampler2D sat, highp sampler2D noiseSums, highp sampler2D crimpEnds, vec2 uv, vec3 wi, vec3 wo, vec2 dUVdx, vec2 dUVdy) {
  filteredPixel(p, weave, sat, noiseSums, crimpEnds, uv, dUVdx, dUVdy);
  return shadeFilteredPixel(p.fresnelF0, wi, wo);
}
`;
