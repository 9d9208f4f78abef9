// GLSL twin of the per-thread colours of src/model/fabric.ts (threadColour, yarnColors' colours)
// and of src/model/analytic/colours.ts (boxYarnColours). Both live in one RGBA32F texture,
// THREAD_COLOUR_TABLE_WIDTH texels wide, read as one long row (threadColourTable in
// src/model/analytic/colours.ts lays it out): each end's diffuse and specular (two texels a
// thread), each pick's, then for the face and the back the warp's and the weft's running sums
// over their combined repeat (a header of the means, then two texels an entry). The texture is
// one global sampler, not a parameter: five call chains of every mode read thread colours.
import { THREAD_COLOUR_TABLE_WIDTH } from '../model/index.ts';

export const threadColoursGlsl = /* glsl */ `
#define THREAD_COLOUR_TABLE_WIDTH ${THREAD_COLOUR_TABLE_WIDTH}
uniform highp sampler2D fabricThreadColours;

vec4 threadColourTexel(int i) {
  return texelFetch(fabricThreadColours, ivec2(i % THREAD_COLOUR_TABLE_WIDTH, i / THREAD_COLOUR_TABLE_WIDTH), 0);
}

// The colours of end (warpUp) or pick \`index\`, its sequence repeating on its own length; the
// warp's diffuse faded towards weftDiffuse by warpFade (a wash).
void threadColour(FabricParams p, bool warpUp, int index, out vec3 kd, out vec3 ks) {
  float n = warpUp ? p.threadColourCounts.x : p.threadColourCounts.y;
  int i = clamp(int(weftWrap(float(index), n)), 0, int(n) - 1);
  int at = 2 * (warpUp ? i : int(p.threadColourCounts.x) + i);
  kd = threadColourTexel(at).rgb;
  ks = threadColourTexel(at + 1).rgb;
  kd = warpUp ? mix(kd, p.weftDiffuse, p.warpFade) : kd;
}

// centredIntegral of the model: the table's running sums at x threads (kd and share in \`sums\`,
// ks in \`ksSums\`), whole repeats folded in, the part thread linearly.
void colourIntegral(int table, float period, float x, out vec4 sums, out vec3 ksSums) {
  float k = floor(x);
  float q = floor(k / period);
  int r = clamp(int(k - q * period), 0, int(period) - 1);
  float f = x - k;
  int e0 = table + 2 + 2 * r;
  int eP = table + 2 + 2 * int(period);
  vec4 a = threadColourTexel(e0);
  vec4 b = threadColourTexel(e0 + 2);
  sums = q * threadColourTexel(eP) + a + f * (b - a);
  vec3 as = threadColourTexel(e0 + 1).rgb;
  vec3 bs = threadColourTexel(e0 + 3).rgb;
  ksSums = q * threadColourTexel(eP + 1).rgb + as + f * (bs - as);
}

// The mean colours of one type's threads under [lo, hi), each weighted by its overlap and its
// line's share of the type on top (the face's or the back's table, by fabricBack).
void boxYarnColours(FabricParams p, float lo, float hi, bool warpUp, out vec3 kd, out vec3 ks) {
  threadColour(p, warpUp, int(floor(0.5 * (lo + hi))), kd, ks);
  vec2 periods = p.colourPeriods;
  vec2 sizes = 2.0 * (periods + 2.0);
  int table = 2 * int(p.threadColourCounts.x + p.threadColourCounts.y)
    + int((fabricBack ? sizes.x + sizes.y : 0.0) + (warpUp ? 0.0 : sizes.x));
  float period = warpUp ? periods.x : periods.y;
  float len = hi - lo;
  vec4 mean = threadColourTexel(table);
  vec3 meanKs = threadColourTexel(table + 1).rgb;
  vec4 s0;
  vec4 s1;
  vec3 k0;
  vec3 k1;
  colourIntegral(table, period, lo, s0, k0);
  colourIntegral(table, period, hi, s1, k1);
  vec4 sums = s1 - s0 + len * mean;
  vec3 ksSum = k1 - k0 + len * meanKs;
  if (len > 1e-6 && sums.a > 1e-4 * len) {
    // Floored at 0 as the model's: the centred sums' cancellation can leave a 0 a hair below it.
    kd = max(sums.rgb / sums.a, 0.0);
    ks = max(ksSum / sums.a, 0.0);
    kd = warpUp ? mix(kd, p.weftDiffuse, p.warpFade) : kd;
  }
}
`;
