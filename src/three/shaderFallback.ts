// What a renderer does when one of its shader programs fails to compile or link on this GPU:
// installShaderFallback(renderer) takes over three's renderer.debug.onShaderError, reports each
// failed program once through console.error with the driver's logs, and remembers its cache key;
// a WovenFabricMaterial whose program is among them steps down to a simpler anti-aliasing mode at
// its next draw (WovenFabricMaterial.fallBackFromFailedShader: any mode -> the seed's 'lod' ->
// 'none'), so the cloth shows, a little less filtered, instead of a blank canvas.
//
// three checks a program when it is first used (WebGLProgram's onFirstUse), inside the draw that
// needs it: that draw is lost, the next one falls back. A viewport redraws (onFailure); a one-shot
// render (the CLI's render page) that saw shaderFailureCount rise renders again. A program that
// "fails" because the WebGL context is lost is no failure: three sees no link status then and
// calls nothing.
import type * as THREE from 'three';

/** One failed program, as installShaderFallback reports it. */
export interface ShaderFailure {
  /** three's name of the program (a ShaderMaterial's name; '' for the built-in materials). */
  programName: string;
  /** The material's customProgramCacheKey() ('' when none could be found). */
  materialKey: string;
  /** The driver's program, vertex and fragment shader logs, with the lines around the first error. */
  log: string;
}

interface FallbackState {
  /** Each failed program's cache-key parts (three joins them with ','; customProgramCacheKey is one). */
  failedKeys: Set<string>[];
  onFailure?: (failure: ShaderFailure) => void;
}

const states = new WeakMap<THREE.WebGLRenderer, FallbackState>();

/** The source lines around the first `ERROR: 0:<line>` of a shader log, numbered. */
function sourceNear(source: string, log: string): string {
  const m = /ERROR: \d+:(\d+)/.exec(log);
  if (!m) return '';
  const line = Number(m[1]);
  const lines = source.split('\n');
  const from = Math.max(line - 3, 1);
  const to = Math.min(line + 2, lines.length);
  const out: string[] = [];
  for (let i = from; i <= to; i++) out.push(`${i === line ? '>' : ' '}${String(i).padStart(5)}: ${lines[i - 1]}`);
  return out.join('\n');
}

function shaderLog(gl: WebGL2RenderingContext, shader: WebGLShader, kind: string): string {
  if (gl.getShaderParameter(shader, gl.COMPILE_STATUS) !== false) return '';
  const log = (gl.getShaderInfoLog(shader) ?? '').trim();
  const near = sourceNear(gl.getShaderSource(shader) ?? '', log);
  return `${kind} shader: ${log || '(the driver gave no log)'}${near ? `\n${near}` : ''}`;
}

/**
 * Take over `renderer`'s shader-error reporting (renderer.debug.onShaderError): each failed
 * program is reported once through console.error, with the driver's logs and what falls back, and
 * `onFailure` is called (a viewport redraws there, so the fallback shows). Installing again
 * replaces `onFailure` and keeps what failed.
 */
export function installShaderFallback(renderer: THREE.WebGLRenderer, onFailure?: (failure: ShaderFailure) => void): void {
  let state = states.get(renderer);
  if (!state) {
    state = { failedKeys: [] };
    states.set(renderer, state);
  }
  state.onFailure = onFailure;
  const own = state;
  renderer.debug.checkShaderErrors = true;
  renderer.debug.onShaderError = (gl, program, vertexShader, fragmentShader) => {
    if (gl.isContextLost()) return;
    const failed = (renderer.info.programs ?? []).find((p) => p.program === program);
    const cacheKey = failed?.cacheKey ?? '';
    const parts = new Set(cacheKey.split(','));
    const materialKey = [...parts].find((k) => k.startsWith('weft-fabric-')) ?? '';
    own.failedKeys.push(parts);
    const programLog = (gl.getProgramInfoLog(program) ?? '').trim();
    const log = [
      programLog ? `program: ${programLog}` : '',
      shaderLog(gl as WebGL2RenderingContext, vertexShader, 'vertex'),
      shaderLog(gl as WebGL2RenderingContext, fragmentShader, 'fragment'),
    ].filter((s) => s !== '').join('\n');
    const programName = failed?.name ?? '';
    const what = materialKey
      ? `WovenFabricMaterial (${materialKey}) falls back to a simpler anti-aliasing mode (the seed's 'lod', then 'none')`
      : 'the objects drawn with it stay blank';
    console.error(`Weft: a shader program${programName ? ` (${programName})` : ''} failed to compile or link on this GPU; ${what}.\n${log || '(the driver gave no log)'}`);
    own.onFailure?.({ programName, materialKey, log });
  };
}

/**
 * Whether a program of `material` (by its customProgramCacheKey()) failed on `renderer`
 * (installShaderFallback). Asked at every draw: the key is built only once some program has failed.
 */
export function shaderProgramFailed(renderer: THREE.WebGLRenderer, material: { customProgramCacheKey(): string }): boolean {
  const state = states.get(renderer);
  if (!state || state.failedKeys.length === 0) return false;
  const materialKey = material.customProgramCacheKey();
  return state.failedKeys.some((parts) => parts.has(materialKey));
}

/** How many programs have failed on `renderer` so far (a one-shot render that saw the count rise draws again: its materials have stepped down). */
export function shaderFailureCount(renderer: THREE.WebGLRenderer): number {
  return states.get(renderer)?.failedKeys.length ?? 0;
}
