/**
 * How the render harness notices that its page or browser is gone and ends cleanly: one
 * `HarnessFailure` for a crashed page, a closed page or browser, and work past its deadline, so
 * that whatever awaits the page learns of it at once (instead of waiting on a promise that never
 * settles), and a close that cannot hang (the browser process is killed when it does not quit).
 */
import type { Browser, Page } from 'playwright-core';

/** What ended the page's work. */
export type HarnessFailureKind = 'crashed' | 'closed' | 'timeout';

/** The page or the browser failed, or work on it ran past its deadline; the message is one line. */
export class HarnessFailure extends Error {
  override readonly name = 'HarnessFailure';
  constructor(
    readonly kind: HarnessFailureKind,
    message: string,
  ) {
    super(message);
  }
}

export function isHarnessFailure(e: unknown): e is HarnessFailure {
  return e instanceof HarnessFailure;
}

/**
 * Watches a page and its browser: `failed` rejects with a HarnessFailure the first time the page
 * crashes (Chromium's renderer died: out of memory, most often), the page closes, or the browser
 * disconnects, unless `expectClose()` was called first (a close the harness asked for).
 */
export interface FailureWatch {
  readonly failed: Promise<never>;
  /** The failure seen so far, if any. */
  readonly failure: HarnessFailure | undefined;
  /** The harness is closing on purpose: closes from now on are not failures. */
  expectClose(): void;
}

function browserExited(): HarnessFailure {
  return new HarnessFailure('closed', 'the browser exited before the render finished (it was killed, or it crashed)');
}

export function watchForFailure(page: Page, browser: Browser): FailureWatch {
  let failure: HarnessFailure | undefined;
  let closing = false;
  let reject!: (e: HarnessFailure) => void;
  const failed = new Promise<never>((_resolve, r) => {
    reject = r;
  });
  failed.catch(() => undefined); // nobody may be waiting when it fails
  const fail = (f: HarnessFailure): void => {
    if (closing || failure) return;
    failure = f;
    reject(f);
  };
  page.on('crash', () => fail(new HarnessFailure('crashed', 'the render page crashed (Chromium ran out of memory, or its GPU process failed)')));
  // A browser that exits closes its pages first: wait a moment to say which it was.
  page.on('close', () => {
    setTimeout(() => fail(browser.isConnected() ? new HarnessFailure('closed', 'the render page was closed before it finished') : browserExited()), 100).unref?.();
  });
  browser.on('disconnected', () => fail(browserExited()));
  return {
    failed,
    get failure() {
      return failure;
    },
    expectClose: () => {
      closing = true;
    },
  };
}

/**
 * `work`, unless `watch` fails first or `timeoutMs` passes (then a HarnessFailure of kind
 * "timeout" saying `what` did not finish in time). The timer never keeps Node alive.
 */
export async function guarded<T>(work: Promise<T>, watch: FailureWatch, what: string, timeoutMs?: number): Promise<T> {
  work.catch(() => undefined); // its own rejection after a failure won out is expected
  let timer: ReturnType<typeof setTimeout> | undefined;
  const racers: Promise<T>[] = [work, watch.failed];
  if (timeoutMs !== undefined && Number.isFinite(timeoutMs)) {
    racers.push(
      new Promise<never>((_resolve, reject) => {
        timer = setTimeout(() => reject(new HarnessFailure('timeout', `${what} did not finish within ${formatSeconds(timeoutMs)}`)), timeoutMs);
        timer.unref?.();
      }),
    );
  }
  try {
    return await Promise.race(racers);
  } catch (e) {
    // Playwright's own error for a crashed or closed target ("Target crashed", "Target page,
    // context or browser has been closed") can win the race against the event: report the event.
    throw watch.failure ?? e;
  } finally {
    if (timer) clearTimeout(timer);
  }
}

/** "300 s", "1.5 s". */
export function formatSeconds(ms: number): string {
  return `${+(ms / 1000).toFixed(1)} s`;
}

/** The browser's process id, asked over CDP (Chromium only); undefined when it cannot be had. */
export async function browserProcessId(browser: Browser): Promise<number | undefined> {
  try {
    const session = await browser.newBrowserCDPSession();
    const info = (await session.send('SystemInfo.getProcessInfo')) as { processInfo?: Array<{ type?: string; id?: number }> };
    await session.detach().catch(() => undefined);
    return info.processInfo?.find((p) => p.type === 'browser')?.id;
  } catch {
    return undefined;
  }
}

/** How long a close may take before the browser is killed. */
export const CLOSE_DEADLINE_MS = 5_000;

/** Resolves after `ms`, without keeping Node alive. */
function delay(ms: number): Promise<'late'> {
  return new Promise((resolve) => setTimeout(() => resolve('late'), ms).unref?.());
}

/** Kills a process by id (SIGKILL); false when there is none. */
export function killProcess(pid: number | undefined): boolean {
  if (pid === undefined) return false;
  try {
    process.kill(pid, 'SIGKILL');
    return true;
  } catch {
    return false;
  }
}

/**
 * Closes `browser`, killing its process `pid` when the close does not finish within
 * `deadlineMs` (a renderer stuck in a loop or out of memory can keep a polite close waiting).
 */
export async function closeBrowser(browser: Browser, pid: number | undefined, deadlineMs = CLOSE_DEADLINE_MS): Promise<void> {
  const closed = browser.close().then(
    () => 'closed' as const,
    () => 'closed' as const,
  );
  if ((await Promise.race([closed, delay(deadlineMs)])) === 'late') killProcess(pid);
}

/** Runs `close`, giving up after `deadlineMs` (for servers whose close can wait on open sockets). */
export async function closeWithin(close: () => Promise<unknown>, deadlineMs = CLOSE_DEADLINE_MS): Promise<void> {
  await Promise.race([close().catch(() => undefined), delay(deadlineMs)]);
}
