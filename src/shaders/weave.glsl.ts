// GLSL twin of src/model/weave.ts. The weave table is an RGBA16UI texture, one texel a cell:
// (warpUp, floatStart, floatLength, endless), built on the CPU by buildWeaveTable(): the face's
// table in rows 0..H-1, the back's (buildWeaveTable(backPattern())) in rows H..2H-1.
export const weaveGlsl = /* glsl */ `
struct WeaveSample {
  bool warpUp;
  int yarnIndex;
  float sigmaAlong;
  float sigmaAcross;
  float alongCoord;
  float floatLength;
  bool floatEndless;
};

// True on the cloth's back faces (the material sets it from gl_FrontFacing): lookups read the
// back's half of the weave table, the model's fabricBack(params).
bool fabricBack = false;

// The pattern's repeat in cells: the table holds two of them, face above back.
ivec2 weaveRepeat(highp usampler2D weave) {
  ivec2 size = textureSize(weave, 0);
  return ivec2(size.x, size.y / 2);
}

// Non-negative remainder of a whole number x by n, exact in float32 for |x| < 2^24.
float weftWrap(float x, float n) {
  return x - n * floor(x / n);
}

WeaveSample weaveLookup(highp usampler2D weave, vec2 threadsPerUnit, vec2 uv) {
  ivec2 size = weaveRepeat(weave);
  float U = uv.x * threadsPerUnit.x;
  float V = uv.y * threadsPerUnit.y;
  float endF = floor(U);
  float pickF = floor(V);
  float fu = U - endF;
  float fv = V - pickF;
  // clamp() guards a remainder that float rounding pushes onto n itself.
  int i = clamp(int(weftWrap(endF, float(size.x))), 0, size.x - 1);
  int j = clamp(int(weftWrap(pickF, float(size.y))), 0, size.y - 1);
  uvec4 t = texelFetch(weave, ivec2(i, fabricBack ? j + size.y : j), 0);
  WeaveSample s;
  s.warpUp = t.x == 1u;
  float along = s.warpUp ? fv : fu;
  float across = s.warpUp ? fu : fv;
  s.yarnIndex = int(s.warpUp ? endF : pickF);
  s.floatLength = float(t.z);
  s.sigmaAlong = 2.0 * (float(t.y) + along) / s.floatLength - 1.0;
  s.sigmaAcross = 2.0 * across - 1.0;
  s.alongCoord = along;
  s.floatEndless = t.w == 1u;
  return s;
}
`;
