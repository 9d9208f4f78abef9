// The studio's light and background: a few lighting setups a product photographer would reach
// for, a key light the designer turns around the cloth, and the colour behind it. A setup is laid
// over a scene that buildScene made (src/three/scenes/index.ts): its key light is the scene's
// `sun` (the one that casts the shadow), its fill the `sky` hemisphere light, and its image-based
// light three's RoomEnvironment (the only one that needs an environment map; the others are
// HDR-free, so they cost nothing to switch to). The key light keeps its distance from the scene's
// light target and moves on a sphere around it: azimuth from +z towards +x, elevation above the
// horizon.
import * as THREE from 'three';
import { roomEnvironment } from '../three/scenes/index.ts';

export const lightingNames = ['room', 'softbox', 'daylight', 'spotlight'] as const;
export type LightingName = (typeof lightingNames)[number];

export const backgroundNames = ['dark', 'grey', 'light'] as const;
export type BackgroundName = (typeof backgroundNames)[number];

interface LightingSetup {
  label: string;
  key: { color: number; intensity: number };
  fill: { sky: number; ground: number; intensity: number };
  /** RoomEnvironment's intensity, 0 for none. */
  environment: number;
}

export const lightingSetups: Readonly<Record<LightingName, LightingSetup>> = Object.freeze({
  // buildScene's own lights: what `weft render` and the benches show.
  room: { label: 'Studio room', key: { color: 0xffffff, intensity: 2.6 }, fill: { sky: 0xe8eeff, ground: 0x3a3632, intensity: 0.35 }, environment: 0.12 },
  // A large soft source: a weaker key, a strong even fill, no environment map.
  softbox: { label: 'Softbox', key: { color: 0xfff8f0, intensity: 1.6 }, fill: { sky: 0xf4f4f4, ground: 0x8a8a8a, intensity: 1.1 }, environment: 0 },
  // Warm sun and a blue sky: strong shadows, cool shade.
  daylight: { label: 'Daylight', key: { color: 0xfff1d8, intensity: 3.2 }, fill: { sky: 0xa9c8ff, ground: 0x4a4236, intensity: 0.55 }, environment: 0 },
  // One hard light in a dark room: the sheen of the floats at its strongest.
  spotlight: { label: 'Single spot', key: { color: 0xffffff, intensity: 3.6 }, fill: { sky: 0xffffff, ground: 0x000000, intensity: 0.06 }, environment: 0 },
});

export const backgroundLabels: Readonly<Record<BackgroundName, string>> = Object.freeze({ dark: 'Dark', grey: 'Grey', light: 'Light' });
const backgroundColours: Readonly<Record<BackgroundName, number>> = Object.freeze({ dark: 0x2a2a2a, grey: 0x6b6d70, light: 0xd9d9d6 });

export interface LightingChoice {
  lighting: LightingName;
  /** Degrees around the vertical, from +z towards +x; null keeps the scene's own direction. */
  keyAzimuthDeg: number | null;
  /** Degrees above the horizon, 5 to 90; null keeps the scene's own direction. */
  keyElevationDeg: number | null;
  background: BackgroundName;
}

/** The azimuth and elevation, in degrees, of a light at `position` seen from `target`. */
export function keyAngles(position: THREE.Vector3, target: THREE.Vector3): { azimuthDeg: number; elevationDeg: number } {
  const d = position.clone().sub(target);
  const azimuth = (THREE.MathUtils.radToDeg(Math.atan2(d.x, d.z)) + 360) % 360;
  const elevation = THREE.MathUtils.radToDeg(Math.atan2(d.y, Math.hypot(d.x, d.z)));
  return { azimuthDeg: azimuth, elevationDeg: elevation };
}

/** What applyLighting needs to put back the scene's own key direction. */
interface SceneLights {
  sun: THREE.DirectionalLight;
  sky: THREE.HemisphereLight;
  /** The sun's position as buildScene placed it. */
  home: THREE.Vector3;
}

function sceneLights(scene: THREE.Scene): SceneLights {
  const sun = scene.getObjectByName('sun');
  const sky = scene.getObjectByName('sky');
  if (!(sun instanceof THREE.DirectionalLight) || !(sky instanceof THREE.HemisphereLight)) {
    throw new Error('applyLighting: the scene has no `sun` directional light and `sky` hemisphere light (was it made by buildScene?)');
  }
  const home = (sun.userData.home as THREE.Vector3 | undefined) ?? sun.position.clone();
  sun.userData.home = home;
  return { sun, sky, home };
}

/** The key light's angles as buildScene placed it: the defaults of the key light's controls. */
export function sceneKeyAngles(scene: THREE.Scene): { azimuthDeg: number; elevationDeg: number } {
  const { sun, home } = sceneLights(scene);
  return keyAngles(home, sun.target.position);
}

/** Lays a lighting setup, key direction and background over a scene made by buildScene. */
export function applyLighting(scene: THREE.Scene, renderer: THREE.WebGLRenderer, choice: LightingChoice): void {
  const setup = lightingSetups[choice.lighting];
  const { sun, sky, home } = sceneLights(scene);
  sun.color.setHex(setup.key.color);
  sun.intensity = setup.key.intensity;
  sky.color.setHex(setup.fill.sky);
  sky.groundColor.setHex(setup.fill.ground);
  sky.intensity = setup.fill.intensity;

  const target = sun.target.position;
  const own = keyAngles(home, target);
  const azimuth = THREE.MathUtils.degToRad(choice.keyAzimuthDeg ?? own.azimuthDeg);
  const elevation = THREE.MathUtils.degToRad(THREE.MathUtils.clamp(choice.keyElevationDeg ?? own.elevationDeg, 5, 90));
  const distance = home.distanceTo(target);
  sun.position.set(
    target.x + distance * Math.cos(elevation) * Math.sin(azimuth),
    target.y + distance * Math.sin(elevation),
    target.z + distance * Math.cos(elevation) * Math.cos(azimuth),
  );
  sun.updateMatrixWorld();

  scene.environment = setup.environment > 0 ? roomEnvironment(renderer) : null;
  scene.environmentIntensity = setup.environment;
  scene.background = new THREE.Color(backgroundColours[choice.background]);
}
