// What the cloth worker (clothWorker.ts) and its controller (ClothController.ts) share: the
// messages between them and the layout of a frame, which the controller's main-thread fallback
// fills the same way.
import type { ClothSolver, ClothSolverOptions } from './clothSolver.ts';

/** Floats per vertex in a frame: position (3), normal (3), tangent (4). */
export const FRAME_STRIDE = 10;

export type ClothRequest =
  | {
      type: 'init';
      options: ClothSolverOptions;
      /** Steps per second (the step is 1 / hz). */
      hz: number;
      /** Start asleep, showing the given shape until a grab or the wind wakes the cloth. */
      asleep: boolean;
    }
  | { type: 'grab'; vertex: number; target: [number, number, number] }
  | { type: 'drag'; target: [number, number, number] }
  | { type: 'release' }
  | { type: 'wind'; on: boolean }
  | { type: 'reset'; epoch: number }
  /** A frame's buffer, back from the controller. */
  | { type: 'buffer'; buffer: ArrayBuffer };

export type ClothReply =
  | {
      type: 'frame';
      /** FRAME_STRIDE floats per vertex: all positions, then all normals, then all tangents. Then 6 floats: the bounding box (min, max). */
      buffer: ArrayBuffer;
      /** The reset count this frame belongs to (frames of an earlier epoch are stale). */
      epoch: number;
      /** Whether the cloth is still moving (false: this is the last frame before it sleeps). */
      moving: boolean;
      /** Mean time of one solver step over the last second, ms. */
      stepMs: number;
      /** Simulated seconds. */
      time: number;
    }
  | { type: 'error'; message: string };

/** Fills `out` (FRAME_STRIDE * count + 6 floats) from the solver: positions, normals, tangents, bounds. */
export function writeFrame(solver: ClothSolver, out: Float32Array): void {
  const n = solver.count;
  const positions = solver.positions;
  out.set(positions, 0);
  const normals = solver.computeNormals();
  out.set(normals, 3 * n);
  solver.computeTangents(out.subarray(6 * n, 10 * n), normals);
  let x0 = Infinity;
  let y0 = Infinity;
  let z0 = Infinity;
  let x1 = -Infinity;
  let y1 = -Infinity;
  let z1 = -Infinity;
  for (let k = 0; k < 3 * n; k += 3) {
    const x = positions[k];
    const y = positions[k + 1];
    const z = positions[k + 2];
    if (x < x0) x0 = x;
    if (x > x1) x1 = x;
    if (y < y0) y0 = y;
    if (y > y1) y1 = y;
    if (z < z0) z0 = z;
    if (z > z1) z1 = z;
  }
  out.set([x0, y0, z0, x1, y1, z1], FRAME_STRIDE * n);
}
