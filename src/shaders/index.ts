export { brdfGlsl } from './brdf.glsl.ts';
export { weaveGlsl } from './weave.glsl.ts';
export { yarnGlsl } from './yarn.glsl.ts';
export { fabricGlsl, fabricParamsGlsl } from './fabric.glsl.ts';
export { filteredGlsl } from './filtered.glsl.ts';
