/**
 * What acts on the cloth's particles besides gravity and the constraints (clothSolver.ts): the
 * breeze, a force along each particle's normal, and the internal damping, a pull of each
 * particle's velocity towards its neighbours'. Both work on the solver's lattice of particles
 * (row-major, nu x nv, x y z per particle), as plain arithmetic on its typed arrays.
 */
import { gridNormals } from './clothNormals.ts';

/**
 * Internal damping: each particle's velocity v moves a share k towards its four neighbours' mean
 * (the pinned ones, inverse mass w 0, excepted); tmp is scratch as long as v. Smooth motion keeps
 * its velocity; the zig-zag modes that stiff constraints and contacts leave buzzing at the
 * lattice's own scale lose a share of theirs every step.
 */
export function smoothVelocities(v: Float32Array, w: Float32Array, nu: number, nv: number, k: number, tmp: Float32Array): void {
  tmp.set(v);
  for (let j = 0; j < nv; j++) {
    for (let i = 0; i < nu; i++) {
      const p = j * nu + i;
      if (w[p] === 0) continue;
      let n = 0;
      let sx = 0;
      let sy = 0;
      let sz = 0;
      if (i > 0) (n++, (sx += tmp[3 * p - 3]), (sy += tmp[3 * p - 2]), (sz += tmp[3 * p - 1]));
      if (i < nu - 1) (n++, (sx += tmp[3 * p + 3]), (sy += tmp[3 * p + 4]), (sz += tmp[3 * p + 5]));
      if (j > 0) (n++, (sx += tmp[3 * (p - nu)]), (sy += tmp[3 * (p - nu) + 1]), (sz += tmp[3 * (p - nu) + 2]));
      if (j < nv - 1) (n++, (sx += tmp[3 * (p + nu)]), (sy += tmp[3 * (p + nu) + 1]), (sz += tmp[3 * (p + nu) + 2]));
      const p3 = 3 * p;
      v[p3] += k * (sx / n - tmp[p3]);
      v[p3 + 1] += k * (sy / n - tmp[p3 + 1]);
      v[p3 + 2] += k * (sz / n - tmp[p3 + 2]);
    }
  }
}

/**
 * The breeze at time t (seconds) with peak strength W: a wind whose heading swings slowly about
 * the vertical and whose strength travels across the cloth as a wave; each particle (positions x,
 * velocities v) is pushed along its normal (into `normals`, scratch) by the wind's normal component
 * relative to its own velocity, so the leeward sides lift and ripple, the windward ones press on
 * the box, and the top (square to a level wind) is left alone. The accelerations go into `acc`.
 */
export function windAccelerations(x: Float32Array, v: Float32Array, nu: number, nv: number, t: number, W: number, normals: Float32Array, acc: Float32Array): Float32Array {
  const count = nu * nv;
  const n = gridNormals(x, nu, nv, normals);
  const heading = 0.6 + 1.3 * Math.sin(0.13 * t);
  const dx = Math.cos(heading);
  const dz = Math.sin(heading);
  const dy = 0.15;
  const k = (2 * Math.PI) / 0.9; // wavelength, metres
  const omega = 2 * Math.PI * 0.35; // Hz
  for (let i3 = 0; i3 < 3 * count; i3 += 3) {
    const along = x[i3] * dx + x[i3 + 2] * dz;
    const across = -x[i3] * dz + x[i3 + 2] * dx;
    const gust = 0.55 + 0.45 * Math.sin(k * along - omega * t + 2.1 * Math.sin(3.1 * across + 0.7 * t));
    const s = W * gust;
    const rx = s * dx - 0.3 * v[i3];
    const ry = s * dy - 0.3 * v[i3 + 1];
    const rz = s * dz - 0.3 * v[i3 + 2];
    const nx = n[i3];
    const ny = n[i3 + 1];
    const nz = n[i3 + 2];
    const dn = rx * nx + ry * ny + rz * nz;
    acc[i3] = dn * nx;
    acc[i3 + 1] = dn * ny;
    acc[i3 + 2] = dn * nz;
  }
  return acc;
}
