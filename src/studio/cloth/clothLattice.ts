/**
 * The lattice of particles under the drape's mesh, and how the mesh follows it. The cloth solver
 * (clothSolver.ts) simulates a coarser grid than the mesh it moves: by default a particle on every
 * other vertex of the mesh's grid (`simStride` 2: 76 x 64 particles for the drape's 150 x 126
 * vertices). With one constraint pass per substep, how far a hanging cloth sags grows with the
 * square of the particles along it and the cost with their number: on the full grid the drape's
 * corners sag more than twice as far for the same substeps, at twice the cost or more.
 *
 * The lattice's rest shape is the mesh sampled at the lattice's flat-cloth points. Each mesh
 * vertex is the bilinear interpolation of its lattice cell plus its own offset from that
 * interpolation in the rest shape, carried in the lattice's local frame (interpolated from the
 * lattice vertices' frames, so it is continuous). At rest the mesh is exactly the drape it was
 * given, with every fine fold and the tight wrap over the box's edges; moved, that detail rides
 * along. The vertices are then kept out of the box and above the floor (clothObstacles.ts).
 */
import type { ClothObstacles } from './clothObstacles.ts';
import { gridFrames } from './clothNormals.ts';

/** How the mesh follows the lattice (simStride > 1). */
export interface Upsampling {
  /** Per mesh vertex: the lattice index of its cell's first corner. */
  cell: Int32Array;
  /** Per mesh vertex: the bilinear fractions along u and v. */
  fu: Float32Array;
  fv: Float32Array;
  /** Per mesh vertex: its rest offset from the interpolated lattice, in the local frame (3 each). */
  detail: Float32Array;
  /** Per lattice vertex: the frame (u tangent, v tangent, normal; 9 each), refreshed before use. */
  frames: Float32Array;
  /** The lattice's row length (simNu). */
  row: number;
}

/**
 * The lattice's rest positions ((cu + 1) x (cv + 1) particles): the mesh m (nu x nv vertices)
 * sampled bilinearly at the lattice's flat-cloth points.
 */
export function sampleMesh(m: Float32Array, nu: number, nv: number, cu: number, cv: number): Float32Array {
  const out = new Float32Array(3 * (cu + 1) * (cv + 1));
  for (let J = 0; J <= cv; J++) {
    const fj = (J * (nv - 1)) / cv;
    const j = Math.min(nv - 2, Math.floor(fj));
    const b = fj - j;
    for (let I = 0; I <= cu; I++) {
      const fi = (I * (nu - 1)) / cu;
      const i = Math.min(nu - 2, Math.floor(fi));
      const a = fi - i;
      const k00 = 3 * (j * nu + i);
      const k10 = k00 + 3;
      const k01 = k00 + 3 * nu;
      const k11 = k01 + 3;
      const o = 3 * (J * (cu + 1) + I);
      for (let c = 0; c < 3; c++) {
        out[o + c] = (1 - b) * ((1 - a) * m[k00 + c] + a * m[k10 + c]) + b * ((1 - a) * m[k01 + c] + a * m[k11 + c]);
      }
    }
  }
  return out;
}

/**
 * How the mesh (rest shape m, nu x nv vertices) follows the lattice (rest shape `rest`, cu x cv
 * cells): each vertex's cell, its fractions in it and its rest detail in the cell's frame.
 */
export function buildUpsampling(m: Float32Array, nu: number, nv: number, rest: Float32Array, cu: number, cv: number): Upsampling {
  const count = nu * nv;
  const snu = cu + 1;
  const snv = cv + 1;
  const cell = new Int32Array(count);
  const fu = new Float32Array(count);
  const fv = new Float32Array(count);
  const detail = new Float32Array(3 * count);
  const frames = new Float32Array(9 * snu * snv);
  for (let j = 0; j < nv; j++) {
    const cj = (j * cv) / (nv - 1);
    const J = Math.min(cv - 1, Math.floor(cj));
    for (let i = 0; i < nu; i++) {
      const ci = (i * cu) / (nu - 1);
      const I = Math.min(cu - 1, Math.floor(ci));
      const k = j * nu + i;
      cell[k] = J * snu + I;
      fu[k] = ci - I;
      fv[k] = cj - J;
    }
  }
  const up: Upsampling = { cell, fu, fv, detail, frames, row: snu };
  // The rest offsets, in the rest frames.
  gridFrames(rest, snu, snv, frames);
  const P = [0, 0, 0];
  const F = new Float32Array(9);
  for (let k = 0; k < count; k++) {
    interpolate(up, k, F, 0, rest, P);
    const dx = m[3 * k] - P[0];
    const dy = m[3 * k + 1] - P[1];
    const dz = m[3 * k + 2] - P[2];
    // The interpolated frame is nearly orthonormal; solve exactly with its inverse (3 x 3).
    const inv = invert3(F);
    detail[3 * k] = inv[0] * dx + inv[1] * dy + inv[2] * dz;
    detail[3 * k + 1] = inv[3] * dx + inv[4] * dy + inv[5] * dz;
    detail[3 * k + 2] = inv[6] * dx + inv[7] * dy + inv[8] * dz;
  }
  return up;
}

/**
 * The mesh (out, its vertices up.cell.length) from the lattice's positions x (simNu x simNv):
 * each vertex its cell's corners plus its rest detail in each corner's frame, weighted
 * bilinearly; those near the box or under the floor kept out (obstacles.keepOut).
 */
export function upsample(up: Upsampling, x: Float32Array, simNu: number, simNv: number, out: Float32Array, obstacles: ClothObstacles): void {
  const fr = up.frames;
  gridFrames(x, simNu, simNv, fr);
  const d = up.detail;
  const cell = up.cell;
  const fu = up.fu;
  const fv = up.fv;
  const row = up.row;
  const count = cell.length;
  const F = new Float32Array(9);
  const q = [0, 0, 0];
  const g = [0, 0, 0];
  const [bx0, by0, bz0, bx1, by1, bz1, floor] = obstacles.meshReach;
  for (let k = 0; k < count; k++) {
    const c00 = cell[k];
    const u = fu[k];
    const v = fv[k];
    const w00 = (1 - u) * (1 - v);
    const w10 = u * (1 - v);
    const w01 = (1 - u) * v;
    const w11 = u * v;
    const a = d[3 * k];
    const b = d[3 * k + 1];
    const c = d[3 * k + 2];
    // Each corner's position plus the detail in its frame, weighted.
    q[0] = q[1] = q[2] = 0;
    addCorner(q, w00, x, fr, c00, a, b, c);
    addCorner(q, w10, x, fr, c00 + 1, a, b, c);
    addCorner(q, w01, x, fr, c00 + row, a, b, c);
    addCorner(q, w11, x, fr, c00 + row + 1, a, b, c);
    const py = q[1];
    if (py < floor || (q[0] > bx0 && q[0] < bx1 && py > by0 && py < by1 && q[2] > bz0 && q[2] < bz1)) {
      // Near the box or under the floor: the interpolated normal, and keep the vertex out.
      interpolate(up, k, F, 6);
      obstacles.keepOut(q, F, g);
    }
    out[3 * k] = q[0];
    out[3 * k + 1] = q[1];
    out[3 * k + 2] = q[2];
  }
}

/** Adds to P lattice vertex p's position plus the detail (a, b, c) in its frame, times weight w. */
function addCorner(P: number[], w: number, x: Float32Array, fr: Float32Array, p: number, a: number, b: number, c: number): void {
  const p3 = 3 * p;
  const f = 9 * p;
  P[0] += w * (x[p3] + a * fr[f] + b * fr[f + 3] + c * fr[f + 6]);
  P[1] += w * (x[p3 + 1] + a * fr[f + 1] + b * fr[f + 4] + c * fr[f + 7]);
  P[2] += w * (x[p3 + 2] + a * fr[f + 2] + b * fr[f + 5] + c * fr[f + 8]);
}

/**
 * Mesh vertex k's interpolated lattice frame (up.frames), into F from float `from` of the 9 on
 * (6: the normal alone); and, given lattice positions x, its interpolated position into P.
 */
function interpolate(up: Upsampling, k: number, F: Float32Array, from: number, x?: Float32Array, P?: number[]): void {
  const c00 = up.cell[k];
  const a = up.fu[k];
  const b = up.fv[k];
  const w00 = (1 - a) * (1 - b);
  const w10 = a * (1 - b);
  const w01 = (1 - a) * b;
  const w11 = a * b;
  const row = up.row;
  const c10 = c00 + 1;
  const c01 = c00 + row;
  const c11 = c01 + 1;
  if (x && P) for (let q = 0; q < 3; q++) P[q] = w00 * x[3 * c00 + q] + w10 * x[3 * c10 + q] + w01 * x[3 * c01 + q] + w11 * x[3 * c11 + q];
  const f = up.frames;
  for (let q = from; q < 9; q++) F[q] = w00 * f[9 * c00 + q] + w10 * f[9 * c10 + q] + w01 * f[9 * c01 + q] + w11 * f[9 * c11 + q];
}

/**
 * The inverse of the 3 x 3 matrix M whose columns are the vectors F[0..2], F[3..5], F[6..8], row-major:
 * it maps an offset to its coordinates (a, b, c) with offset = a F0 + b F1 + c F2.
 */
function invert3(F: Float32Array): number[] {
  const m00 = F[0], m10 = F[1], m20 = F[2];
  const m01 = F[3], m11 = F[4], m21 = F[5];
  const m02 = F[6], m12 = F[7], m22 = F[8];
  const c00 = m11 * m22 - m12 * m21;
  const c01 = m02 * m21 - m01 * m22;
  const c02 = m01 * m12 - m02 * m11;
  const c10 = m12 * m20 - m10 * m22;
  const c11 = m00 * m22 - m02 * m20;
  const c12 = m02 * m10 - m00 * m12;
  const c20 = m10 * m21 - m11 * m20;
  const c21 = m01 * m20 - m00 * m21;
  const c22 = m00 * m11 - m01 * m10;
  const det = m00 * c00 + m01 * c10 + m02 * c20;
  const k = Math.abs(det) > 1e-12 ? 1 / det : 0;
  return [c00 * k, c01 * k, c02 * k, c10 * k, c11 * k, c12 * k, c20 * k, c21 * k, c22 * k];
}
