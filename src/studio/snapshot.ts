// The studio's picture export: the viewport's view at a size the designer chooses, supersampled
// the way `weft render` does it (the render page's AaPipeline: N x N stratified jittered renders
// averaged in linear light, then three's tone mapping and sRGB once), as a PNG. The viewport's own
// camera, size and loop are left as they were: the snapshot renders through a copy of the camera
// at the picture's aspect, on the same renderer (the material's programs are already compiled
// there), and puts the renderer's size back afterwards.
import * as THREE from 'three';
import { AaPipeline } from '../cli/page/aaPipeline.ts';
import { hasFloatRenderTargets } from '../cli/page/render.ts';
import type { Viewport } from './viewport.ts';

/** `weft render`'s default supersampling, per axis. */
export const SNAPSHOT_SSAA = 3;
/** Largest side of a snapshot, pixels (WebGL2 guarantees render targets of 2048; most GPUs 8192+). */
export const SNAPSHOT_MAX_SIDE = 4096;

export class SnapshotError extends Error {}

/** Checks a size the designer typed; the message names the field. */
export function checkSnapshotSize(width: number, height: number, maxSide: number = SNAPSHOT_MAX_SIDE): void {
  for (const [name, v] of [['width', width], ['height', height]] as const) {
    if (!Number.isInteger(v) || v < 16 || v > maxSide) throw new SnapshotError(`picture ${name}: ${v} px is not a whole number from 16 to ${maxSide}`);
  }
}

/** The viewport's view as a PNG of `width` x `height`, `ssaa` x `ssaa` samples a pixel. */
export async function snapshotPng(viewport: Viewport, width: number, height: number, ssaa: number = SNAPSHOT_SSAA): Promise<Blob> {
  const { renderer } = viewport;
  const maxSide = Math.min(SNAPSHOT_MAX_SIDE, renderer.capabilities.maxTextureSize);
  checkSnapshotSize(width, height, maxSide);
  const shown = viewport.current;
  if (!shown || viewport.contextLost) throw new SnapshotError('there is no view to take a picture of (the scene is still loading or the GPU context is lost)');
  if (!hasFloatRenderTargets(renderer)) throw new SnapshotError('this GPU cannot render to float targets (EXT_color_buffer_float), which the supersampled picture needs');

  const camera = shown.camera.clone();
  camera.aspect = width / height;
  camera.updateProjectionMatrix();
  const ratio = renderer.getPixelRatio();
  const size = renderer.getSize(new THREE.Vector2());
  renderer.setAnimationLoop(null);
  let pipeline: AaPipeline | null = null;
  try {
    renderer.setPixelRatio(1);
    renderer.setSize(width, height, false);
    pipeline = new AaPipeline(renderer, shown.scene, camera, width, height, { ssaa, post: 'none' });
    await pipeline.ready();
    pipeline.render(renderer, shown.scene);
    // Read in the same task as the render: the canvas keeps no drawing buffer after it is shown.
    const base64 = renderer.domElement.toDataURL('image/png').slice('data:image/png;base64,'.length);
    return new Blob([Uint8Array.from(atob(base64), (c) => c.charCodeAt(0))], { type: 'image/png' });
  } finally {
    pipeline?.dispose();
    renderer.setRenderTarget(null);
    renderer.setPixelRatio(ratio);
    renderer.setSize(size.x, size.y, false);
    viewport.start();
  }
}
