// The frame-time readout: the median interval between the last second's frames, which a single
// slow frame (a shader compile, a garbage collection) does not move, unlike a mean. Pure: the
// viewport feeds it the time of each frame, the readout shows `medianMs`.

/** Frames whose start lies in the last `windowMs`, and their median interval. */
export class FrameStats {
  private readonly times: number[] = [];
  /** The last median there was (kept through a pause, when the view draws nothing). */
  private last: number | null = null;

  constructor(private readonly windowMs = 1000) {}

  /** A frame started at `now` (ms, e.g. requestAnimationFrame's time stamp). */
  frame(now: number): void {
    this.times.push(now);
    while (this.times.length > 2 && now - this.times[0]! > this.windowMs) this.times.shift();
    this.last = this.medianMs ?? this.last;
  }

  /** The median of the last window with two frames or more, even after a pause; null before any. */
  get lastMedianMs(): number | null {
    return this.medianMs ?? this.last;
  }

  /** Forget the frames so far (after a pause: the gap is no frame time). */
  reset(): void {
    this.times.length = 0;
  }

  /** Median interval between the window's frames in ms; null before two frames. */
  get medianMs(): number | null {
    const n = this.times.length;
    if (n < 2) return null;
    const gaps = this.times.slice(1).map((t, i) => t - this.times[i]!).sort((a, b) => a - b);
    const m = gaps.length >> 1;
    return gaps.length % 2 ? gaps[m]! : (gaps[m - 1]! + gaps[m]!) / 2;
  }
}

/** "16.7 ms (60 fps)"; "–" before there is a measure. */
export function formatFrameTime(ms: number | null): string {
  if (ms === null || !(ms > 0)) return '– ms';
  return `${ms < 100 ? ms.toFixed(1) : Math.round(ms)} ms (${Math.round(1000 / ms)} fps)`;
}
