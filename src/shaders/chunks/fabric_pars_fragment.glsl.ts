// fabric_pars_fragment: the fragment shader's fabric declarations: the model's GLSL (fabricGlsl),
// the material's uniforms and textures (the baked mode's textures under FABRIC_BAKED, the wash's
// under FABRIC_WASH), the per-fragment state that main() sets and RE_Direct_WovenFabric reads,
// and the cloth-frame helpers. WovenFabricMaterial injects it after three's
// `#include <lights_physical_pars_fragment>`, ahead of fabric_shade_jitter_pars_fragment and
// fabric_lights_pars_fragment.
import { fabricGlsl } from '../index.ts';

/**
 * The fabric's uniform struct and the textures every mode reads (the weave table, its summed-area
 * table, the noise prefix sums, the float ends); shared with the GPU probe (src/three/probe.ts).
 */
export const fabricTexturesPars = /* glsl */ `uniform FabricParams fabric;
uniform highp usampler2D fabricWeave;
uniform highp usampler2D fabricWeaveSat;
uniform highp sampler2D fabricNoiseSums;
uniform highp sampler2D fabricCrimpEnds;
`;

/** The baked mode's four statistics textures (src/model/baked.ts, BAKED_CHANNELS). */
export const fabricBakedTexturesPars = /* glsl */ `uniform highp sampler2DArray fabricBaked0;
uniform highp sampler2DArray fabricBaked1;
uniform highp sampler2DArray fabricBaked2;
uniform highp sampler2DArray fabricBaked3;
`;

export const fabricParsFragment = /* glsl */ `
${fabricGlsl}
${fabricTexturesPars}uniform float fabricIblRoughness;
#ifdef FABRIC_BAKED
${fabricBakedTexturesPars}#endif
#ifdef FABRIC_WASH
uniform sampler2D fabricWash;
// garment uv -> wash texture st: st = uv * xy + zw
uniform vec4 fabricWashTransform;
#endif
// The fabric at this pixel: the uniform, with the warp washed where a wash map says so (without
// a wash, the uniform itself: no per-pixel copy of the struct).
#ifdef FABRIC_WASH
FabricParams fabricPx;
#else
#define fabricPx fabric
#endif
varying vec4 vFabricTangent;

// Per-fragment fabric state, set in main() (fabric_frame_fragment) and read by
// RE_Direct_WovenFabric and the debug view.
vec2 fabricDuvDx;   // the pixel footprint: uv derivatives (taken in uniform control flow)
vec2 fabricDuvDy;
float fabricAlpha;  // the seed's LOD alpha (FABRIC_SEED_LOD)
vec2 fabricUv;      // where the weave is shaded: vUv, or vUv moved by the shading jitter
vec3 fabricTu;      // cloth x (along u, the weft direction), view space
vec3 fabricTv;      // cloth y (along v, the warp direction), view space
vec3 fabricNg;      // cloth z (the unperturbed normal), view space
vec3 fabricN;       // perturbed yarn normal, cloth frame
WeaveSample fabricSample;

vec3 fabricToCloth(vec3 d) {
  return vec3(dot(d, fabricTu), dot(d, fabricTv), dot(d, fabricNg));
}

// Whether T has a part in the surface of normal N long enough to normalise: finite, not zero,
// and more than FABRIC_TANGENT_MIN_SINE of T's length (a tangent within a few hundredths of a
// degree of the normal, which rounding would turn any way). NaN fails every comparison.
#define FABRIC_TANGENT_MIN_SINE 1e-3
bool fabricTangentUsable(vec3 T, vec3 N) {
  float t2 = dot(T, T);
  vec3 inSurface = T - dot(T, N) * N;
  return t2 > 0.0 && t2 < 1e30 && dot(inSurface, inSurface) > FABRIC_TANGENT_MIN_SINE * FABRIC_TANGENT_MIN_SINE * t2;
}

// A unit tangent of the surface of unit normal N, any one, continuous in N but at N.z = -1
// (Duff et al. 2017, "Building an orthonormal basis, revisited"): the frame of a surface that
// gives no tangent at all (a uv triangle of zero area without a vertex tangent).
vec3 fabricSurfaceTangent(vec3 N) {
  float s = N.z >= 0.0 ? 1.0 : -1.0;
  float a = -1.0 / (s + N.z);
  return vec3(1.0 + s * N.x * N.x * a, s * N.x * N.y * a, -s * N.x);
}

// Tangent frame from screen-space derivatives (Schueler 2013), for geometry without tangents.
void fabricDerivativeFrame(vec3 eyePos, vec3 N, vec2 uv, out vec3 Tu, out vec3 Tv) {
  vec3 q0 = dFdx(eyePos);
  vec3 q1 = dFdy(eyePos);
  vec2 st0 = dFdx(uv);
  vec2 st1 = dFdy(uv);
  vec3 q1perp = cross(q1, N);
  vec3 q0perp = cross(N, q0);
  Tu = q1perp * st0.x + q0perp * st1.x;
  Tv = q1perp * st0.y + q0perp * st1.y;
}
`;
