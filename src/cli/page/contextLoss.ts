/**
 * The render page's watch on its WebGL context: counts losses, asks for the context back (the
 * lost event's preventDefault, which three's renderer does too), and waits for the restore, so a
 * render that lost its context can draw again on the restored one (main.ts) or fail with
 * ContextLostError saying why. Waits at most RESTORE_WAIT_MS (`window.weftContextRestoreWaitMs`
 * overrides it, for tests).
 */

/** How long a render waits for a lost context to come back, ms. */
export const RESTORE_WAIT_MS = 10000;

declare global {
  interface Window {
    /** Overrides RESTORE_WAIT_MS (tests that lose the context for good). */
    weftContextRestoreWaitMs?: number;
  }
}

export class ContextLostError extends Error {
  override readonly name = 'ContextLostError';
  constructor(why: string) {
    super(`the WebGL context was lost during the render (${why})`);
  }
}

export class ContextLossWatch {
  /** Losses since the page started. */
  losses = 0;
  private waiters: Array<() => void> = [];

  constructor(
    canvas: HTMLCanvasElement,
    private readonly gl: WebGL2RenderingContext,
  ) {
    canvas.addEventListener('webglcontextlost', (e) => {
      e.preventDefault();
      this.losses++;
    });
    canvas.addEventListener('webglcontextrestored', () => {
      // After the event's other listeners (three's renderer re-creates its state in its own).
      setTimeout(() => {
        const waiters = this.waiters;
        this.waiters = [];
        for (const w of waiters) w();
      }, 0);
    });
  }

  /** Whether the context is lost now (true at once after a loss, before its event). */
  get lost(): boolean {
    return this.gl.isContextLost();
  }

  /** Resolves once the context is back; rejects with ContextLostError when it stays lost. */
  restored(): Promise<void> {
    if (!this.lost) return new Promise((resolve) => setTimeout(resolve, 0));
    const waitMs = window.weftContextRestoreWaitMs ?? RESTORE_WAIT_MS;
    return new Promise((resolve, reject) => {
      const timer = setTimeout(() => {
        this.waiters = this.waiters.filter((w) => w !== done);
        reject(new ContextLostError(`it did not come back within ${waitMs} ms`));
      }, waitMs);
      const done = () => {
        clearTimeout(timer);
        resolve();
      };
      this.waiters.push(done);
    });
  }
}
