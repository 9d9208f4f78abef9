// weft/model: the float64 reference of the fabric model. Pure functions, no three.js, no DOM.
export * from './params.ts';
export * from './weave.ts';
export * from './brdf.ts';
export * from './yarn.ts';
export * from './fabric.ts';
export * from './filtered.ts';
export * from './baked.ts';
export * from './presets.ts';
export * from './color.ts';
export * from './vec3.ts';
export * from './wash.ts';
