// Undo and redo for the studio: a History keeps the states the designer went through, each with
// the label of the change that made it ("colour change"), so that the undo and redo buttons can say
// what they will do. A slider drag sends a state on every input event; pushes that share a coalesce
// key and follow each other within a second replace one another, so one drag is one undo step.
// The states are kept whole (the studio's document is small and immutable), and the oldest are
// dropped past a limit. The clock is injectable so that tests can step time by hand.

/** One state and the change that produced it (no label for the first state). */
interface Entry<T> {
  state: T;
  label: string | undefined;
}

export interface HistoryOptions {
  /** Most undo steps kept; older ones are dropped. Default 200. */
  limit?: number;
  /** Milliseconds now; Date.now unless a test steps time by hand. */
  now?: () => number;
  /** Pushes with the same coalesce key this close together (ms) are one step. Default 1000. */
  coalesceMs?: number;
}

export interface PushOptions {
  /** What the change was, for the buttons' tooltips: "colour change" gives "Undo colour change". */
  label?: string;
  /**
   * Pushes with this key following the previous push (with the same key) within the coalescing
   * window replace it instead of adding a step: a slider drag, a colour picker moved.
   */
  coalesce?: string;
}

export class History<T> {
  private readonly limit: number;
  private readonly now: () => number;
  private readonly coalesceMs: number;
  /** entries[index] is the current state; entries above index are the redo steps. */
  private entries: Entry<T>[];
  private index = 0;
  /** The key and time of the last push, while the next push may still join it. */
  private lastPush: { key: string; at: number } | null = null;

  constructor(initial: T, { limit = 200, now = Date.now, coalesceMs = 1000 }: HistoryOptions = {}) {
    if (!Number.isInteger(limit) || limit < 1) throw new RangeError(`History: limit must be a whole number of steps from 1, got ${limit}`);
    this.limit = limit;
    this.now = now;
    this.coalesceMs = coalesceMs;
    this.entries = [{ state: initial, label: undefined }];
  }

  /** The state the studio shows. */
  get current(): T {
    return this.entries[this.index].state;
  }

  get canUndo(): boolean {
    return this.index > 0;
  }

  get canRedo(): boolean {
    return this.index < this.entries.length - 1;
  }

  /** The label of the change undo would revert (undefined when there is none or it had no label). */
  get undoLabel(): string | undefined {
    return this.canUndo ? this.entries[this.index].label : undefined;
  }

  /** The label of the change redo would make again. */
  get redoLabel(): string | undefined {
    return this.canRedo ? this.entries[this.index + 1].label : undefined;
  }

  /** Number of undo steps available. */
  get undoDepth(): number {
    return this.index;
  }

  /** A new state after a change; the redo steps are dropped. */
  push(state: T, opts: PushOptions = {}): void {
    const at = this.now();
    const joins =
      opts.coalesce !== undefined &&
      this.lastPush !== null &&
      this.lastPush.key === opts.coalesce &&
      at - this.lastPush.at <= this.coalesceMs &&
      this.index > 0 &&
      this.index === this.entries.length - 1;
    this.lastPush = opts.coalesce === undefined ? null : { key: opts.coalesce, at };
    if (joins) {
      // Same drag: the step keeps the state before the drag below it and takes the newest state.
      this.entries[this.index] = { state, label: opts.label ?? this.entries[this.index].label };
      return;
    }
    this.entries.length = this.index + 1;
    this.entries.push({ state, label: opts.label });
    this.index++;
    // The limit counts undo steps: the current state and `limit` states before it.
    const excess = this.entries.length - (this.limit + 1);
    if (excess > 0) {
      this.entries.splice(0, excess);
      this.index -= excess;
    }
  }

  /** Back one step: the state before, or null when there is none. */
  undo(): T | null {
    this.lastPush = null;
    if (!this.canUndo) return null;
    this.index--;
    return this.current;
  }

  /** Forward one step: the state undone last, or null when there is none. */
  redo(): T | null {
    this.lastPush = null;
    if (!this.canRedo) return null;
    this.index++;
    return this.current;
  }

  /** Forget every step: `state` becomes the only one (a document opened from a file). */
  reset(state: T): void {
    this.entries = [{ state, label: undefined }];
    this.index = 0;
    this.lastPush = null;
  }
}
