// Undo and redo: five labelled changes undone and redone in order with the buttons' labels, a new
// change dropping the redo steps, a slider drag (pushes with one coalesce key less than a second
// apart, on a hand-stepped clock) undone as one step, and the oldest steps dropped past the limit.
import { describe, expect, it } from 'vitest';
import { History } from '../../src/studio/history.ts';

/** A clock the test steps by hand. */
function fakeClock() {
  let t = 0;
  return { now: () => t, advance: (ms: number) => void (t += ms) };
}

describe('History', () => {
  it('undoes and redoes five changes in order, labelling each', () => {
    const h = new History('a');
    expect([h.canUndo, h.canRedo, h.undoLabel, h.redoLabel]).toEqual([false, false, undefined, undefined]);
    const labels = ['weave change', 'colour change', 'density change', 'yarn change', 'light change'];
    ['b', 'c', 'd', 'e', 'f'].forEach((s, i) => h.push(s, { label: labels[i] }));
    expect(h.current).toBe('f');
    expect(h.undoLabel).toBe('light change');

    const undone: (string | null)[] = [];
    const undoLabels: (string | undefined)[] = [];
    while (h.canUndo) {
      undoLabels.push(h.undoLabel);
      undone.push(h.undo());
    }
    expect(undone).toEqual(['e', 'd', 'c', 'b', 'a']);
    expect(undoLabels).toEqual([...labels].reverse());
    expect(h.undo()).toBeNull();
    expect(h.current).toBe('a');
    expect(h.redoLabel).toBe('weave change');

    const redone: (string | null)[] = [];
    while (h.canRedo) redone.push(h.redo());
    expect(redone).toEqual(['b', 'c', 'd', 'e', 'f']);
    expect(h.redo()).toBeNull();
  });

  it('drops the redo steps on a new change', () => {
    const h = new History(0);
    h.push(1, { label: 'one' });
    h.push(2, { label: 'two' });
    h.undo();
    expect(h.canRedo).toBe(true);
    h.push(3, { label: 'three' });
    expect(h.canRedo).toBe(false);
    expect(h.undo()).toBe(1);
    expect(h.undo()).toBe(0);
  });

  it('makes one step of a drag: pushes with one coalesce key less than a second apart', () => {
    const clock = fakeClock();
    const h = new History(0, { now: clock.now });
    for (let v = 1; v <= 30; v++) {
      h.push(v, { label: 'yarn roundness', coalesce: 'yarnCurvature' });
      clock.advance(100);
    }
    expect(h.current).toBe(30);
    expect(h.undoDepth).toBe(1);
    expect(h.undoLabel).toBe('yarn roundness');
    expect(h.undo()).toBe(0);
    expect(h.redo()).toBe(30);

    // A pause of more than a second starts a new step; so does another key, or a push without one.
    clock.advance(1500);
    h.push(31, { coalesce: 'yarnCurvature' });
    clock.advance(10);
    h.push(32, { coalesce: 'fresnelF0' });
    clock.advance(10);
    h.push(33);
    clock.advance(10);
    h.push(34, { coalesce: 'fresnelF0' });
    expect(h.undoDepth).toBe(5);
    expect([h.undo(), h.undo(), h.undo(), h.undo(), h.undo()]).toEqual([33, 32, 31, 30, 0]);
  });

  it('does not join a push to a step that was undone and redone', () => {
    const clock = fakeClock();
    const h = new History('a', { now: clock.now });
    h.push('b', { coalesce: 'k' });
    h.undo();
    h.redo();
    h.push('c', { coalesce: 'k' });
    expect(h.undoDepth).toBe(2);
    expect(h.undo()).toBe('b');
  });

  it('keeps at most `limit` undo steps, dropping the oldest', () => {
    const h = new History(0, { limit: 3 });
    for (let v = 1; v <= 10; v++) h.push(v, { label: `set ${v}` });
    expect(h.undoDepth).toBe(3);
    expect([h.undo(), h.undo(), h.undo(), h.undo()]).toEqual([9, 8, 7, null]);
    expect(h.current).toBe(7);
    expect(h.redoLabel).toBe('set 8');
    expect(new History(0).undoDepth).toBe(0);
    expect(() => new History(0, { limit: 0 })).toThrow(/limit must be a whole number of steps from 1, got 0/);
  });

  it('forgets everything on reset', () => {
    const h = new History(1);
    h.push(2);
    h.reset(5);
    expect([h.current, h.canUndo, h.canRedo]).toEqual([5, false, false]);
  });

  it('keeps 200 steps by default', () => {
    const h = new History(0);
    for (let v = 1; v <= 250; v++) h.push(v);
    expect(h.undoDepth).toBe(200);
  });
});
