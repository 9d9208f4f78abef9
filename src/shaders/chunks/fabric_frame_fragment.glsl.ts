// fabric_frame_fragment: the fabric's part of the fragment's main(): the pixel footprint, the
// washed fabric (FABRIC_WASH), the shaded point (with fabric_shade_jitter_fragment), the cloth
// frame, then what shades the pixel: the centre sample of the weave, bent by the seed's LOD
// (FABRIC_SEED_LOD), or Weft's filtered yarns (FABRIC_FILTERED, from the baked statistics under
// FABRIC_BAKED); last, three's PhysicalMaterial set from the yarns for its image-based and
// hemisphere light. WovenFabricMaterial injects it after three's
// `#include <lights_physical_fragment>`, before three's lights loop calls RE_Direct.
export const fabricFrameFragment = /* glsl */ `
fabricDuvDx = dFdx(vUv);
#ifdef FABRIC_WASH
fabricPx = washFabric(fabric, texture(fabricWash, vUv * fabricWashTransform.xy + fabricWashTransform.zw).r);
#endif
fabricDuvDy = dFdy(vUv);
fabricUv = vUv;
#include <fabric_shade_jitter_fragment>
{
  // The back of the cloth shows the back's weave (fabricBack). three flips the winding for
  // BackSide, so there every drawn face is a back face.
#ifdef FLIP_SIDED
  fabricBack = gl_FrontFacing;
#else
  fabricBack = !gl_FrontFacing;
#endif
  // The cloth frame in view space: geometric normal, tangent along u, bitangent along v. On a
  // back face three has turned the normal towards the viewer; u and v keep their directions, so
  // the frame is the face's mirrored, as the cloth is when seen from behind.
  fabricNg = normalize(normal);
  // Tangent along u: the vertex tangent, else one from screen-space derivatives, else any
  // direction in the surface (fabricSurfaceTangent), whichever comes first with a usable part in
  // the surface. A zero tangent, one along the normal, a NaN one, and a uv triangle of zero area
  // (no uv derivatives) each fall through, so the frame is never NaN.
  vec3 Tu;
  vec3 Tv;
  if (dot(vFabricTangent.xyz, vFabricTangent.xyz) > 0.25 && fabricTangentUsable(vFabricTangent.xyz, fabricNg)) {
    Tu = vFabricTangent.xyz;
    Tv = cross(fabricNg, Tu) * vFabricTangent.w * (fabricBack ? -1.0 : 1.0);
  } else {
    fabricDerivativeFrame(-vViewPosition, fabricNg, vUv, Tu, Tv);
    if (!fabricTangentUsable(Tu, fabricNg)) {
      Tu = fabricSurfaceTangent(fabricNg);
      Tv = cross(fabricNg, Tu);
    }
  }
  fabricTu = normalize(Tu - dot(Tu, fabricNg) * fabricNg);
  // Re-orthogonalise v too, keeping its side (uv handedness).
  fabricTv = cross(fabricNg, fabricTu) * (dot(cross(fabricNg, fabricTu), Tv) < 0.0 ? -1.0 : 1.0);

  vec3 kd;
  vec3 ks;
#ifndef FABRIC_FILTERED
  // The centre sample (the filtered modes have their filtered yarns instead).
  fabricSample = weaveLookup(fabricWeave, fabricPx.threadsPerUnit, fabricUv);
  fabricN = yarnNormal(fabricPx, fabricSample);
  yarnColors(fabricPx, fabricSample, kd, ks);
  vec3 iblN = fabricN;
  float iblOcclusion = yarnOcclusion(fabricN);
#else
  vec3 iblN;
  float iblOcclusion;
#endif
  fabricAlpha = lodAlpha(fabricPx.threadsPerUnit, fabricDuvDx, fabricDuvDy);
#if defined(FABRIC_SEED_LOD)
  iblN = normalize(fabricN * (1.0 - fabricAlpha) + vec3(0.0, 0.0, fabricAlpha));
  iblOcclusion = iblN.z;
#elif defined(FABRIC_BAKED)
  bakedPixel(fabricPx, fabricWeave, fabricNoiseSums, fabricBaked0, fabricBaked1, fabricBaked2, fabricBaked3, fabricUv, fabricDuvDx, fabricDuvDy);
  // The entries' weighted means (the weights sum to 1).
  filteredMeans(iblN, kd, ks, iblOcclusion);
#elif defined(FABRIC_FILTERED)
  filteredPixel(fabricPx, fabricWeave, fabricWeaveSat, fabricNoiseSums, fabricCrimpEnds, fabricUv, fabricDuvDx, fabricDuvDy);
  // The entries' weighted means (the weights sum to 1).
  filteredMeans(iblN, kd, ks, iblOcclusion);
#endif

  // three's IBL and hemisphere light see the (filtered) yarn normal and the yarn's colours.
  normal = normalize(iblN.x * fabricTu + iblN.y * fabricTv + iblN.z * fabricNg);
  ks *= iblOcclusion;
  material.diffuseColor = kd;
  material.diffuseContribution = kd * (1.0 - fabricPx.fresnelF0);
  material.metalness = 0.0;
  material.roughness = fabricIblRoughness;
  material.specularColor = ks * fabricPx.fresnelF0;
  material.specularColorBlended = material.specularColor;
  material.specularF90 = max(max(ks.r, ks.g), ks.b);
}
`;
