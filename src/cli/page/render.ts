/**
 * Page-side rendering: one scene to a PNG, plus a float render to count
 * non-finite pixels.
 */
import * as THREE from 'three';
import type { NonBackground, RenderResult } from './api.ts';

/** Pixels read back per readPixels call (bounds the Float32Array to 64 MiB). */
const READBACK_PIXELS = 4 * 1024 * 1024;

/** Float-render RGB within this of the background counts as background. */
const BACKGROUND_EPSILON = 1e-5;

export class MissingFloatRenderTargetError extends Error {
  override readonly name = 'MissingFloatRenderTargetError';
}

/** renderer.info.programs.length (0 before the first render). */
export function countPrograms(renderer: THREE.WebGLRenderer): number {
  return renderer.info.programs?.length ?? 0;
}

export function hasFloatRenderTargets(renderer: THREE.WebGLRenderer): boolean {
  return renderer.extensions.has('EXT_color_buffer_float');
}

/** The colour the float render is cleared to, in the working (linear) colour space; null for a texture background. */
function backgroundColour(renderer: THREE.WebGLRenderer, scene: THREE.Scene): THREE.Color | null {
  const bg = scene.background;
  if (bg === null || bg === undefined) return renderer.getClearColor(new THREE.Color());
  if ((bg as THREE.Color).isColor) return (bg as THREE.Color).clone();
  return null;
}

/**
 * Render `scene` once to the canvas at width x height and return the canvas
 * as a base64 PNG (renderer.outputColorSpace and renderer.toneMapping as
 * set), then render it again into an RGBA32F WebGLRenderTarget (linear, no
 * tone mapping: what three does for render targets) and count pixels with a
 * NaN or infinite channel.
 *
 * Sets the renderer's pixel ratio to 1 and its size to width x height, and a
 * PerspectiveCamera's aspect to width / height.
 *
 * @throws MissingFloatRenderTargetError without EXT_color_buffer_float.
 */
export async function renderToPng(
  renderer: THREE.WebGLRenderer,
  scene: THREE.Scene,
  camera: THREE.Camera,
  width: number,
  height: number,
): Promise<Omit<RenderResult, 'ms'>> {
  if (!hasFloatRenderTargets(renderer)) {
    const gl = renderer.getContext();
    throw new MissingFloatRenderTargetError(
      `EXT_color_buffer_float is not available on this WebGL2 context (${gl.getParameter(gl.RENDERER)}), ` +
        'so Weft cannot render to an RGBA32F target to count NaN pixels. ' +
        'Launch Chromium with BROWSER_FLAGS from src/cli/chromium.ts (SwiftShader provides the extension).',
    );
  }

  // Errors of earlier calls are not this render's (three deleting a lost context's objects in the
  // restored one on a dispose raises INVALID_OPERATION, which WebGL keeps until read).
  const gl0 = renderer.getContext();
  while (gl0.getError() !== gl0.NO_ERROR && !gl0.isContextLost());

  renderer.setPixelRatio(1);
  renderer.setSize(width, height, true);
  if ((camera as THREE.PerspectiveCamera).isPerspectiveCamera) {
    const cam = camera as THREE.PerspectiveCamera;
    cam.aspect = width / height;
    cam.updateProjectionMatrix();
  }

  // 1. The canvas: sRGB, tone mapped, 8 bits.
  renderer.setRenderTarget(null);
  renderer.render(scene, camera);
  const png = renderer.domElement.toDataURL('image/png').replace(/^data:image\/png;base64,/, '');
  const programs = countPrograms(renderer);

  // 2. The same scene in RGBA32F.
  const target = new THREE.WebGLRenderTarget(width, height, {
    type: THREE.FloatType,
    format: THREE.RGBAFormat,
    minFilter: THREE.NearestFilter,
    magFilter: THREE.NearestFilter,
    generateMipmaps: false,
    depthBuffer: true,
    stencilBuffer: false,
  });
  let nanCount = 0;
  let nonBackgroundCount = 0;
  const bg = backgroundColour(renderer, scene);
  try {
    renderer.setRenderTarget(target);
    renderer.render(scene, camera);
    renderer.setRenderTarget(null);

    const gl = renderer.getContext();
    const rowsPerRead = Math.max(1, Math.min(height, Math.floor(READBACK_PIXELS / width)));
    const buffer = new Float32Array(rowsPerRead * width * 4);
    for (let y = 0; y < height; y += rowsPerRead) {
      const rows = Math.min(rowsPerRead, height - y);
      const view = rows === rowsPerRead ? buffer : buffer.subarray(0, rows * width * 4);
      // A failed read leaves the sentinel in place: every pixel then counts as NaN, never as clean.
      view.fill(Number.NaN);
      renderer.readRenderTargetPixels(target, 0, y, width, rows, view);
      const err = gl.getError();
      if (err !== gl.NO_ERROR) throw new Error(`reading the RGBA32F render target failed: WebGL error 0x${err.toString(16)}`);
      for (let i = 0; i < view.length; i += 4) {
        const r = view[i]!;
        const g = view[i + 1]!;
        const b = view[i + 2]!;
        const a = view[i + 3]!;
        if (!Number.isFinite(r) || !Number.isFinite(g) || !Number.isFinite(b) || !Number.isFinite(a)) {
          nanCount++;
          nonBackgroundCount++;
        } else if (
          bg !== null &&
          (Math.abs(r - bg.r) > BACKGROUND_EPSILON || Math.abs(g - bg.g) > BACKGROUND_EPSILON || Math.abs(b - bg.b) > BACKGROUND_EPSILON)
        ) {
          nonBackgroundCount++;
        }
      }
    }
  } finally {
    renderer.setRenderTarget(null);
    target.dispose();
  }

  const nonBackground: NonBackground | undefined =
    bg === null ? undefined : { count: nonBackgroundCount, share: nonBackgroundCount / (width * height) };
  return { png, width, height, nanCount, programs, ...(nonBackground ? { nonBackground } : {}) };
}

function disposeMaterial(material: THREE.Material): void {
  for (const value of Object.values(material)) {
    if (value && (value as THREE.Texture).isTexture) (value as THREE.Texture).dispose();
  }
  const uniforms = (material as THREE.ShaderMaterial).uniforms;
  if (uniforms) {
    for (const u of Object.values(uniforms)) {
      const v = u?.value as unknown;
      if (v && (v as THREE.Texture).isTexture) (v as THREE.Texture).dispose();
    }
  }
  material.dispose();
}

/** Dispose every geometry, material and texture reachable from `scene`. */
export function disposeScene(scene: THREE.Scene): void {
  scene.traverse((object) => {
    const mesh = object as THREE.Mesh;
    if (mesh.geometry) mesh.geometry.dispose();
    const material = mesh.material as THREE.Material | THREE.Material[] | undefined;
    if (Array.isArray(material)) material.forEach(disposeMaterial);
    else if (material) disposeMaterial(material);
  });
  for (const t of [scene.background, scene.environment]) {
    if (t && (t as THREE.Texture).isTexture) (t as THREE.Texture).dispose();
  }
}
