/**
 * Finding and launching the Chromium that renders Weft's images.
 *
 * Weft never downloads a browser (no `npx playwright install`): it drives a
 * system Chromium through playwright-core's `executablePath`.
 */
import { accessSync, constants, statSync } from 'node:fs';
import { delimiter, join } from 'node:path';
import type { Browser, LaunchOptions } from 'playwright-core';

/**
 * The one fixed set of Chromium flags Weft renders with, headless or not.
 *
 * - `--use-angle=swiftshader`: render WebGL with ANGLE on SwiftShader (a CPU
 *   Vulkan implementation shipped with Chromium) on every machine, GPU or
 *   not, so that images (and goldens) do not depend on the host's graphics
 *   driver. Without it Chromium uses a real GPU where there is one, and on a
 *   GPU-less host it only reaches SwiftShader through the deprecated
 *   "automatic software fallback" (chrome://gpu: "WebGL: Software only").
 * - `--enable-unsafe-swiftshader`: the explicit opt-in that Chromium's
 *   deprecation of SwiftShader-backed WebGL asks for. Debian's Chromium 156
 *   still gives a context without it, but Chromium builds that have dropped
 *   the software fallback refuse WebGL on SwiftShader unless it is set.
 * - `--ignore-gpu-blocklist`: keeps WebGL2 (and EXT_color_buffer_float)
 *   enabled on hosts whose GPU/driver is blocklisted.
 *
 * Verified on Chromium 156 (Debian 12, headless, no GPU): WebGL2 renderer
 * "ANGLE (Google, Vulkan 1.3.0 (SwiftShader Device (Subzero) (0x0000C0DE)),
 * SwiftShader driver)", EXT_color_buffer_float and OES_texture_float_linear
 * present, MAX_TEXTURE_SIZE 8192.
 */
export const BROWSER_FLAGS: readonly string[] = Object.freeze([
  '--use-angle=swiftshader',
  '--enable-unsafe-swiftshader',
  '--ignore-gpu-blocklist',
]);

/**
 * Flags for hardware-accelerated WebGL (`weft bench speed --gpu`): ANGLE on the host's Vulkan
 * driver, the GPU process on, the blocklist ignored (headless servers' GPUs are often on it). No
 * SwiftShader flag: where no GPU driver answers, Chromium falls back to software on its own, and
 * the bench says so from the renderer string instead of failing.
 */
export const GPU_BROWSER_FLAGS: readonly string[] = Object.freeze([
  '--use-angle=vulkan',
  '--enable-features=Vulkan',
  '--enable-gpu',
  '--ignore-gpu-blocklist',
]);

/** Renderer strings of software rasterisers (a "GPU" run that got one of these timed a CPU). */
export const SOFTWARE_RENDERER = /SwiftShader|llvmpipe|softpipe|lavapipe|Software Rasterizer|Microsoft Basic Render/i;

/** Names tried on PATH, in order, when CHROMIUM_PATH is not set. */
export const CHROMIUM_NAMES: readonly string[] = Object.freeze(['chromium', 'chromium-browser', 'google-chrome']);

/** Tried last, when nothing on PATH matches. */
export const DEFAULT_CHROMIUM_PATH = '/usr/bin/chromium';

export const CHROMIUM_INSTALL_HELP =
  'Install it with `apt-get install -y chromium` (Debian/Ubuntu; prefix sudo if you are not root), ' +
  'or point Weft at an existing Chromium or Chrome with CHROMIUM_PATH=/path/to/chromium.';

/** No usable Chromium: the message says how to install one. */
export class MissingChromiumError extends Error {
  override readonly name = 'MissingChromiumError';
  constructor(reason: string) {
    super(`${reason}. ${CHROMIUM_INSTALL_HELP}`);
  }
}

function isExecutableFile(path: string): boolean {
  try {
    if (!statSync(path).isFile()) return false;
    accessSync(path, constants.X_OK);
    return true;
  } catch {
    return false;
  }
}

export interface FindChromiumEnv {
  CHROMIUM_PATH?: string | undefined;
  PATH?: string | undefined;
}

/**
 * The Chromium executable to use: `CHROMIUM_PATH` if set (an error if it is
 * set but not an executable file; an empty value counts as unset, as the
 * Makefile may export one), else the first of `chromium`, `chromium-browser`,
 * `google-chrome` on PATH, else /usr/bin/chromium (`fallbackPath`, for tests).
 *
 * @throws MissingChromiumError
 */
export function findChromium(env: FindChromiumEnv = process.env, fallbackPath: string = DEFAULT_CHROMIUM_PATH): string {
  const explicit = env.CHROMIUM_PATH?.trim();
  if (explicit) {
    if (isExecutableFile(explicit)) return explicit;
    throw new MissingChromiumError(`Chromium not found: CHROMIUM_PATH=${explicit} is not an executable file`);
  }
  const dirs = (env.PATH ?? '').split(delimiter).filter(Boolean);
  for (const name of CHROMIUM_NAMES) {
    for (const dir of dirs) {
      const candidate = join(dir, name);
      if (isExecutableFile(candidate)) return candidate;
    }
  }
  if (isExecutableFile(fallbackPath)) return fallbackPath;
  throw new MissingChromiumError(
    `Chromium not found: none of ${CHROMIUM_NAMES.join(', ')} is on PATH and ${fallbackPath} does not exist`,
  );
}

export interface LaunchBrowserOptions {
  /** Default true. */
  headless?: boolean;
  /** Default: findChromium(). */
  executablePath?: string;
  /** The flag set (default BROWSER_FLAGS; GPU_BROWSER_FLAGS for hardware acceleration). */
  flags?: readonly string[];
  /** Extra flags after the flag set (for experiments; tests and the CLI use none). */
  extraArgs?: readonly string[];
  /** Launch timeout in ms (default 60 000). */
  timeoutMs?: number;
  /**
   * Let Playwright close the browser on SIGINT, SIGTERM and SIGHUP (default true). The CLI
   * passes false and handles the signals itself, to say what happened and exit with the signal's code.
   */
  handleSignals?: boolean;
}

/** Launch Chromium with BROWSER_FLAGS (or `flags`) through playwright-core. */
export async function launchBrowser(opts: LaunchBrowserOptions = {}): Promise<Browser> {
  if (process.env.WEFT_TEST_NO_BROWSER === '1') {
    throw new Error('this test file starts a browser but runs in the Node project: vitest.config.ts finds browser files by the functions they call (STARTS_A_BROWSER)');
  }
  const executablePath = opts.executablePath ?? findChromium();
  const launchOptions: LaunchOptions = {
    executablePath,
    headless: opts.headless ?? true,
    args: [...(opts.flags ?? BROWSER_FLAGS), ...(opts.extraArgs ?? [])],
    timeout: opts.timeoutMs ?? 60_000,
    ...(opts.handleSignals === false ? { handleSIGINT: false, handleSIGTERM: false, handleSIGHUP: false } : {}),
  };
  const { chromium } = await import('playwright-core'); // loaded when needed: it takes a second or more
  return chromium.launch(launchOptions);
}
