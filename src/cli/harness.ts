/**
 * The render harness: a Vite dev server serving the render page, and a
 * headless Chromium looking at it. Usable from Node scripts and from
 * vitest tests (Node environment).
 *
 *   const h = await startHarness();
 *   try { const r = await h.renderDemo({ width: 64, height: 64 }); ... }
 *   finally { await h.close(); }
 */
import { existsSync } from 'node:fs';
import type { AddressInfo } from 'node:net';
import { fileURLToPath } from 'node:url';
import { join } from 'node:path';
import type { Browser, ConsoleMessage, Page } from 'playwright-core';
import { createServer, type ViteDevServer } from 'vite';
import { launchBrowser } from './chromium.ts';
import { browserProcessId, closeBrowser, closeWithin, guarded, killProcess, watchForFailure, type FailureWatch } from './harnessFailure.ts';
import type { PageInfo, RenderOptions, RenderResult, RenderSize } from './page/api.ts';

import { REPO_ROOT } from './repoRoot.ts';

export { REPO_ROOT };

/** The render page, relative to the server root. */
export const PAGE_PATH = '/src/cli/page/index.html';

/**
 * Vite's dependency cache for the harness; separate from the studio's
 * node_modules/.vite so a running `make studio` and a test run never
 * rewrite each other's optimized deps.
 */
export const HARNESS_CACHE_DIR = join(REPO_ROOT, 'node_modules', '.vite-weft-harness');

/**
 * Bare imports pre-bundled before the page loads. Discovery is off
 * (`noDiscovery`), so Vite never finds a new dependency mid-load and never
 * re-optimizes (the cause of mid-test full reloads); any other bare import
 * is served unbundled, which works for ESM packages. `three/addons/...`
 * needs no entry (its `import 'three'` resolves to this bundle), but other
 * three entry points (`three/webgpu`, `three/tsl`) and CommonJS packages
 * must be added here, or the page gets a second copy of three / fails.
 */
export const PAGE_DEPENDENCIES: readonly string[] = [
  'three',
  // The anti-aliasing pipeline of src/cli/page/aa.ts (bundled with three's shared chunk).
  'three/examples/jsm/postprocessing/EffectComposer.js',
  'three/examples/jsm/postprocessing/Pass.js',
  'three/examples/jsm/postprocessing/ShaderPass.js',
  'three/examples/jsm/postprocessing/OutputPass.js',
  'three/examples/jsm/postprocessing/FXAAPass.js',
  'three/examples/jsm/postprocessing/SMAAPass.js',
];

export interface HarnessOptions {
  /** Page viewport (CSS px, device scale factor 1). Default 1280x720. Render size is independent of it. */
  viewport?: RenderSize;
  /** Default true. */
  headless?: boolean;
  /** Chromium to run; default findChromium(). */
  executablePath?: string;
  /** How long to wait for the page to become ready, ms (default 60 000). */
  readyTimeoutMs?: number;
  /**
   * Vite config file to load before the harness's own settings (which win).
   * Default: the repository's vite.config.ts if there is one (so plugins and
   * aliases match the studio), else none. `false`: none.
   */
  configFile?: string | false;
  /** Receives every page console message and page error as one line (e.g. to echo to stderr). */
  onPageLog?: (line: string) => void;
  /** Re-run Vite's dependency pre-bundling even when its cache is current (a cold start, for testing). */
  forceOptimizeDeps?: boolean;
  /** Chromium's flags (default BROWSER_FLAGS: SwiftShader; GPU_BROWSER_FLAGS for `weft bench speed --gpu`). */
  browserFlags?: readonly string[];
  /** Let Playwright handle SIGINT, SIGTERM and SIGHUP (default true; see LaunchBrowserOptions). */
  handleSignals?: boolean;
}

/** How long one call on the page may take. */
export interface PageCallOptions {
  /** Milliseconds before the call fails with a HarnessFailure of kind "timeout" (default: no limit). */
  timeoutMs?: number;
}

export interface HarnessRenderResult extends RenderResult {
  /** `png` decoded from base64. */
  pngBuffer: Buffer;
}

export interface Harness {
  page: Page;
  browser: Browser;
  server: ViteDevServer;
  /** The page's URL. */
  url: string;
  /** Page console errors, uncaught page errors, failed requests and HTTP errors, in order. */
  errors: string[];
  /** Page console warnings. */
  warnings: string[];
  /** The WebGL context the page got. */
  info: PageInfo;
  /** How many times the page has loaded (1 unless something reloaded it). */
  readonly pageLoads: number;
  /** Milliseconds startHarness took. */
  startMs: number;
  /**
   * `window.weft.render(opts)`. A crashed or closed page, an exited browser and a call past
   * `timeoutMs` reject at once with a HarnessFailure (harnessFailure.ts).
   */
  render(opts: RenderOptions, call?: PageCallOptions): Promise<HarnessRenderResult>;
  /** `window.weft.renderDemo(size)`. */
  renderDemo(size: RenderSize): Promise<HarnessRenderResult>;
  /**
   * Serves `bytes` to the page at the returned URL (same origin, fetched with `fetch`), so that a
   * large input (a garment file) reaches the page without passing through page.evaluate.
   */
  serveBytes(name: string, bytes: Uint8Array): Promise<string>;
  /** Watches the page and browser for a crash or an exit (harnessFailure.ts). */
  readonly watch: FailureWatch;
  /** The browser's process id, when Chromium told it. */
  readonly browserPid: number | undefined;
  /** Close the browser (killing it if it does not quit within seconds) and the server. Safe to call more than once. */
  close(): Promise<void>;
  /** Kill the browser at once (SIGKILL), for a process that is about to exit. */
  kill(): void;
}

function describeConsole(msg: ConsoleMessage): string {
  const loc = msg.location();
  const where = loc.url ? ` (${loc.url.replace(/^https?:\/\/[^/]+/, '')}:${loc.lineNumber + 1})` : '';
  return `console.${msg.type()}: ${msg.text()}${where}`;
}

async function startServer(configFile: string | false, forceOptimizeDeps: boolean): Promise<ViteDevServer> {
  const server = await createServer({
    configFile,
    root: REPO_ROOT,
    cacheDir: HARNESS_CACHE_DIR,
    logLevel: 'error',
    clearScreen: false,
    appType: 'mpa',
    server: {
      host: '127.0.0.1',
      port: 0,
      strictPort: false,
      open: false,
      // Nothing to watch: the harness serves the tree as it is at start, and
      // no file change can trigger a reload. (The WebSocket stays on: with
      // `ws: false` Vite's client, which it always injects, logs connection
      // errors into the page console.)
      watch: null,
    },
    plugins: [
      {
        // Vite merges this inline config over vite.config.ts and skips null values while
        // merging, so `watch: null` above is lost whenever a config file is loaded, and every
        // edit under the root reloads the page mid-run. Set it on the merged config instead.
        name: 'weft-harness-no-watch',
        config(config) {
          (config.server ??= {}).watch = null;
        },
      },
    ],
    optimizeDeps: {
      include: [...PAGE_DEPENDENCIES],
      noDiscovery: true,
      force: forceOptimizeDeps,
    },
  });
  try {
    await server.listen();
  } catch (e) {
    await server.close();
    throw e;
  }
  return server;
}

function serverUrl(server: ViteDevServer): string {
  const address = server.httpServer?.address() as AddressInfo | string | null | undefined;
  if (!address || typeof address === 'string') throw new Error('Vite dev server has no TCP address');
  return `http://127.0.0.1:${address.port}`;
}

/** Start a Vite server and Chromium, open the render page and wait for `window.weftReady`. */
export async function startHarness(opts: HarnessOptions = {}): Promise<Harness> {
  const t0 = Date.now();
  const readyTimeoutMs = opts.readyTimeoutMs ?? 60_000;
  const defaultConfig = join(REPO_ROOT, 'vite.config.ts');
  const configFile = opts.configFile ?? (existsSync(defaultConfig) ? defaultConfig : false);

  let server: ViteDevServer | undefined;
  let browser: Browser | undefined;
  let browserPid: number | undefined;
  let watch: FailureWatch | undefined;
  const closeAll = async (): Promise<void> => {
    const b = browser;
    const s = server;
    browser = undefined;
    server = undefined;
    watch?.expectClose();
    try {
      if (b) await closeBrowser(b, browserPid);
    } finally {
      if (s) await closeWithin(() => s.close());
    }
  };

  try {
    // Browser first: a missing Chromium fails before anything else starts.
    browser = await launchBrowser({
      headless: opts.headless ?? true,
      ...(opts.executablePath ? { executablePath: opts.executablePath } : {}),
      ...(opts.browserFlags ? { flags: opts.browserFlags } : {}),
      ...(opts.handleSignals === false ? { handleSignals: false } : {}),
    });
    browserPid = await browserProcessId(browser);
    server = await startServer(configFile, opts.forceOptimizeDeps ?? false);
    const url = serverUrl(server) + PAGE_PATH;

    const viewport = opts.viewport ?? { width: 1280, height: 720 };
    const context = await browser.newContext({ viewport, deviceScaleFactor: 1 });
    const page = await context.newPage();
    const pageWatch = watchForFailure(page, browser);
    watch = pageWatch;
    const errors: string[] = [];
    const warnings: string[] = [];
    let pageLoads = 0;
    const log = opts.onPageLog;
    page.on('console', (msg) => {
      const line = describeConsole(msg);
      if (msg.type() === 'error') errors.push(line);
      else if (msg.type() === 'warning') warnings.push(line);
      log?.(line);
    });
    page.on('pageerror', (err) => {
      const line = `pageerror: ${err.stack ?? err.message}`;
      errors.push(line);
      log?.(line);
    });
    page.on('crash', () => {
      errors.push('page crashed');
      log?.('page crashed');
    });
    page.on('requestfailed', (req) => {
      const line = `request failed: ${req.url()} (${req.failure()?.errorText ?? 'unknown'})`;
      errors.push(line);
      log?.(line);
    });
    page.on('response', (res) => {
      if (res.status() >= 400) {
        const line = `HTTP ${res.status()}: ${res.url()}`;
        errors.push(line);
        log?.(line);
      }
    });
    page.on('load', () => {
      pageLoads++;
      if (pageLoads > 1) {
        const line = `page reloaded (load #${pageLoads}): something (a Vite full reload?) navigated the render page mid-run`;
        errors.push(line);
        log?.(line);
      }
    });

    await page.goto(url, { waitUntil: 'load', timeout: readyTimeoutMs });
    try {
      await page.waitForFunction(() => window.weftReady === true || typeof window.weftError === 'string', null, {
        timeout: readyTimeoutMs,
        polling: 50,
      });
    } catch (e) {
      throw new Error(
        `render page ${url} did not become ready within ${readyTimeoutMs} ms` +
          (errors.length ? `; page errors:\n  ${errors.join('\n  ')}` : '') +
          `\n(${e instanceof Error ? e.message.split('\n')[0] : String(e)})`,
      );
    }
    const pageError = await page.evaluate(() => window.weftError);
    if (pageError) {
      throw new Error(`render page failed to start: ${pageError}` + (errors.length ? `\n  ${errors.join('\n  ')}` : ''));
    }
    const info = await page.evaluate(() => window.weft!.info());
    if (!info.extColorBufferFloat) {
      warnings.push(`EXT_color_buffer_float is missing on "${info.renderer}": every render will fail (it needs an RGBA32F target to count NaNs)`);
    }

    let servedInputs = 0;
    const startedServer = server;
    const startedBrowser = browser;
    const toResult = (r: RenderResult): HarnessRenderResult => ({ ...r, pngBuffer: Buffer.from(r.png, 'base64') });
    const harness: Harness = {
      page,
      browser: startedBrowser,
      server: startedServer,
      url,
      errors,
      warnings,
      info,
      get pageLoads() {
        return pageLoads;
      },
      startMs: Date.now() - t0,
      render: async (o, call) => toResult(await guarded(page.evaluate((ro) => window.weft!.render(ro), o), pageWatch, 'the render', call?.timeoutMs)),
      renderDemo: async (size) =>
        toResult(await guarded(page.evaluate((s) => window.weft!.renderDemo(s), { width: size.width, height: size.height }), pageWatch, 'the render')),
      serveBytes: async (name, bytes) => {
        const path = `/__weft-input/${servedInputs++}/${encodeURIComponent(name)}`;
        const body = Buffer.from(bytes.buffer, bytes.byteOffset, bytes.byteLength);
        await page.route(serverUrl(startedServer) + path, (route) => route.fulfill({ status: 200, contentType: 'application/octet-stream', body }));
        return path;
      },
      watch: pageWatch,
      browserPid,
      close: closeAll,
      kill: () => {
        pageWatch.expectClose();
        killProcess(browserPid);
      },
    };
    return harness;
  } catch (e) {
    await closeAll().catch(() => undefined);
    throw e;
  }
}
