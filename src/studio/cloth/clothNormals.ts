/**
 * Normals, tangents and frames of a row-major grid of points (the drape's mesh, or the cloth
 * solver's lattice under it), from central differences along the grid (one-sided at its borders).
 * The cloth moves every frame, so these are recomputed every frame: on the grid they cost a few
 * subtractions a vertex, where three's computeVertexNormals and computeTangents walk every
 * triangle. Pure arithmetic on typed arrays (no three), for the solver in its Worker or in Node.
 */

/** Scratch of gridDerivatives: the u difference, the v difference, their cross product. */
const D = new Float64Array(9);

/**
 * The grid's central differences at point (i, j) of nu x nv points x: along u into D[0..2], along
 * v into D[3..5], and their cross product (the unnormalised normal) into D[6..8].
 */
function gridDerivatives(x: Float32Array, nu: number, nv: number, i: number, j: number): void {
  const a = 3 * (j * nu + (i > 0 ? i - 1 : i));
  const b = 3 * (j * nu + (i < nu - 1 ? i + 1 : i));
  const c = 3 * ((j > 0 ? j - 1 : j) * nu + i);
  const d = 3 * ((j < nv - 1 ? j + 1 : j) * nu + i);
  const ux = x[b] - x[a];
  const uy = x[b + 1] - x[a + 1];
  const uz = x[b + 2] - x[a + 2];
  const vx = x[d] - x[c];
  const vy = x[d + 1] - x[c + 1];
  const vz = x[d + 2] - x[c + 2];
  D[0] = ux;
  D[1] = uy;
  D[2] = uz;
  D[3] = vx;
  D[4] = vy;
  D[5] = vz;
  D[6] = uy * vz - uz * vy;
  D[7] = uz * vx - ux * vz;
  D[8] = ux * vy - uy * vx;
}

/** Vertex normals of a row-major grid of nu x nv points (u x v: the drape's front), into out. */
export function gridNormals(x: Float32Array, nu: number, nv: number, out: Float32Array): Float32Array {
  for (let j = 0; j < nv; j++) {
    for (let i = 0; i < nu; i++) {
      gridDerivatives(x, nu, nv, i, j);
      let nx = D[6];
      let ny = D[7];
      let nz = D[8];
      const l = Math.sqrt(nx * nx + ny * ny + nz * nz);
      const k = 3 * (j * nu + i);
      if (l > 0) {
        nx /= l;
        ny /= l;
        nz /= l;
      } else {
        nx = 0;
        ny = 1;
        nz = 0;
      }
      out[k] = nx;
      out[k + 1] = ny;
      out[k + 2] = nz;
    }
  }
  return out;
}

/**
 * The grid's tangents along +u with the uv handedness in w (as three's computeTangents gives: +1
 * where normal x tangent runs along +v), into `out` (4 per vertex), given its vertex normals.
 */
export function gridTangents(x: Float32Array, nu: number, nv: number, normals: Float32Array, out: Float32Array): Float32Array {
  for (let j = 0; j < nv; j++) {
    for (let i = 0; i < nu; i++) {
      gridDerivatives(x, nu, nv, i, j);
      const k = j * nu + i;
      const nx = normals[3 * k];
      const ny = normals[3 * k + 1];
      const nz = normals[3 * k + 2];
      let tx = D[0];
      let ty = D[1];
      let tz = D[2];
      const dn = tx * nx + ty * ny + tz * nz;
      tx -= dn * nx;
      ty -= dn * ny;
      tz -= dn * nz;
      const l = Math.sqrt(tx * tx + ty * ty + tz * tz);
      if (l > 0) {
        tx /= l;
        ty /= l;
        tz /= l;
      }
      // Handedness: (n x t) . dP/dv.
      const bx = ny * tz - nz * ty;
      const by = nz * tx - nx * tz;
      const bz = nx * ty - ny * tx;
      const hand = bx * D[3] + by * D[4] + bz * D[5] < 0 ? -1 : 1;
      out[4 * k] = tx;
      out[4 * k + 1] = ty;
      out[4 * k + 2] = tz;
      out[4 * k + 3] = hand;
    }
  }
  return out;
}

/** Orthonormal frames (u tangent, v tangent, normal) of a grid's vertices, 9 floats each, into out. */
export function gridFrames(x: Float32Array, nu: number, nv: number, out: Float32Array): void {
  for (let j = 0; j < nv; j++) {
    for (let i = 0; i < nu; i++) {
      gridDerivatives(x, nu, nv, i, j);
      let ux = D[0];
      let uy = D[1];
      let uz = D[2];
      let nx = D[6];
      let ny = D[7];
      let nz = D[8];
      let l = Math.sqrt(nx * nx + ny * ny + nz * nz) || 1;
      nx /= l;
      ny /= l;
      nz /= l;
      l = Math.sqrt(ux * ux + uy * uy + uz * uz) || 1;
      ux /= l;
      uy /= l;
      uz /= l;
      const o = 9 * (j * nu + i);
      out[o] = ux;
      out[o + 1] = uy;
      out[o + 2] = uz;
      // n x u: the v tangent, square to both.
      out[o + 3] = ny * uz - nz * uy;
      out[o + 4] = nz * ux - nx * uz;
      out[o + 5] = nx * uy - ny * ux;
      out[o + 6] = nx;
      out[o + 7] = ny;
      out[o + 8] = nz;
    }
  }
}
