// The frame-time readout's median: steady frames give their interval, one slow frame does not
// move it, frames older than the window drop out, and a reset forgets the gap of a pause.
import { describe, expect, it } from 'vitest';
import { FrameStats, formatFrameTime } from '../../src/studio/frameStats.ts';

describe('FrameStats', () => {
  it('gives the median interval of the last second', () => {
    const s = new FrameStats();
    expect(s.medianMs).toBeNull();
    for (let i = 0; i <= 60; i++) s.frame(i * 16);
    expect(s.medianMs).toBe(16);
    s.frame(60 * 16 + 400); // one long frame
    expect(s.medianMs).toBe(16);
  });

  it('drops frames older than the window', () => {
    const s = new FrameStats(1000);
    for (let i = 0; i <= 100; i++) s.frame(i * 10);
    for (let i = 1; i <= 30; i++) s.frame(1000 + i * 50);
    expect(s.medianMs).toBe(50);
  });

  it('forgets a pause after reset, and keeps the last median to show through it', () => {
    const s = new FrameStats();
    s.frame(0);
    s.frame(30);
    s.reset();
    expect(s.medianMs).toBeNull();
    expect(s.lastMedianMs).toBe(30);
    s.frame(5000);
    s.frame(5020);
    expect(s.medianMs).toBe(20);
  });

  it('formats ms and fps', () => {
    expect(formatFrameTime(null)).toBe('– ms');
    expect(formatFrameTime(16.666)).toBe('16.7 ms (60 fps)');
    expect(formatFrameTime(250)).toBe('250 ms (4 fps)');
  });
});
