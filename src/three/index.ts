// weft/three: the three.js layer.
// Tests and benches have their own entry point, src/three/testing.ts (runProbe, setShadingJitter).
export { WovenFabricMaterial, aaModes, aaModeSpecs, debugViews, type AaMode, type AaModeSpec, type DebugView, type WovenFabricMaterialParameters } from './WovenFabricMaterial.ts';
export { buildScene, createDrapeGeometry, sceneNames, distances, metresPerUv, type SceneName, type Distance, type FabricScene } from './scenes/index.ts';
export { createWashTexture } from './washTexture.ts';
export { loadGarment, GarmentError, type Garment } from './garment.ts';
export { installShaderFallback } from './shaderFallback.ts';
export { createJeansGeometry, jeansRegions, garmentScenes, type GarmentSceneName } from './scenes/index.ts';
export { generateWash, DEFAULT_WASH_BASE, WASH_MAX_SIZE, type WashOptions, type GarmentRegions, type GarmentPanel, type GarmentLandmarks, type PanelKind } from './scenes/jeans/index.ts';
