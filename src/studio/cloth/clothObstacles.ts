/**
 * What the cloth lies on: one box (an axis-aligned cuboid) and the floor, and everything that
 * keeps the cloth out of them. The cloth solver (clothSolver.ts) has two grids, and each is kept
 * out its own way. Its particles, after each substep's constraints, collide with the box (kept
 * `thickness` away: a rounded box; a box on the floor has no bottom face) and the floor, with
 * Coulomb friction at the position level on the floor and on the box's top and the upper half of
 * its rounded edges; the grab's target is pushed out likewise. The mesh's vertices, interpolated
 * from the lattice (clothLattice.ts), are then kept out of a rounder box and above the floor by
 * geometry alone: each vertex moved along the cloth's normal, then the mesh's edges that still cut
 * the box near its edges and corners pushed out. All closed-form, no general collision engine:
 * one box and a floor need none.
 */

/** A cuboid, axis-aligned, metres. */
export interface ClothBox {
  min: readonly [number, number, number];
  max: readonly [number, number, number];
}

export interface ObstacleSettings {
  /** The box the cloth lies on; null for none. */
  box: ClothBox | null;
  /** Height of the floor; -Infinity for none. */
  floorY: number;
  /** Distance kept between the particles and the box or floor, metres. */
  thickness: number;
  /** Distance the mesh's own vertices are kept from the box's faces, metres. */
  meshClearance: number;
  /** Radius the box's edges and corners are rounded to for the mesh's vertices, metres. */
  meshEdgeRadius: number;
  /** Static and kinetic friction coefficients. */
  staticFriction: number;
  kineticFriction: number;
}

/** How far the mesh's vertices are kept above the floor (the drape's floorLift). */
const MESH_FLOOR_CLEARANCE = 0.002;
/** How far the mesh's triangle edges are kept from the box itself (its vertices: meshClearance, meshEdgeRadius), metres. */
const MESH_EDGE_CLEARANCE = 0.0015;
/** Box contacts whose normal's y is below this have no friction (see collide). */
const FRICTION_MIN_NY = 0.3;

/**
 * The face of the box (x0 y0 z0)-(x1 y1 z1) nearest to a point inside it (the top on a tie): its
 * outward normal into n, the point's distance to it returned.
 */
function nearestFace(px: number, py: number, pz: number, x0: number, y0: number, z0: number, x1: number, y1: number, z1: number, n: number[]): number {
  let best = y1 - py;
  n[0] = 0;
  n[1] = 1;
  n[2] = 0;
  if (px - x0 < best) (best = px - x0), (n[0] = -1), (n[1] = 0), (n[2] = 0);
  if (x1 - px < best) (best = x1 - px), (n[0] = 1), (n[1] = 0), (n[2] = 0);
  if (pz - z0 < best) (best = pz - z0), (n[0] = 0), (n[1] = 0), (n[2] = -1);
  if (z1 - pz < best) (best = z1 - pz), (n[0] = 0), (n[1] = 0), (n[2] = 1);
  if (py - y0 < best) (best = py - y0), (n[0] = 0), (n[1] = -1), (n[2] = 0);
  return best;
}

export class ClothObstacles {
  readonly box: ClothBox | null;
  /** The box's bottom face; -Infinity for a box standing on the floor (no bottom face to push the cloth through). */
  readonly boxBottom: number;
  readonly floorY: number;
  /** Distance kept between the particles and the box or floor, metres. */
  readonly thickness: number;
  /**
   * Where a mesh vertex may need keepOut: inside the mesh's rounded box's bounds (min x y z, max
   * x y z; empty without a box) or under the floor's clearance (the last entry).
   */
  readonly meshReach: readonly number[];

  private readonly muS: number;
  private readonly muK: number;
  /** The rounded boxes of meshSdf: the mesh's vertices', and its edges' (roundedBox). */
  private readonly meshShape: Float64Array;
  private readonly edgeShape: Float64Array;
  /** Scratch: a gradient, and the contacts' normal. */
  private readonly gradA = [0, 0, 0];
  private readonly normal = [0, 0, 0];
  /** Scratch for clearMeshEdges: each vertex's distance and gradient, valid where stamp = now. */
  private sdfCache: { d: Float32Array; g: Float32Array; stamp: Int32Array; now: number } | null = null;
  /** Scratch: mesh vertices near the box's edges. */
  private nearEdge: Int32Array | null = null;

  constructor(s: ObstacleSettings) {
    const box = s.box;
    this.box = box;
    this.floorY = s.floorY;
    this.boxBottom = box && box.min[1] > s.floorY + 1e-6 ? box.min[1] : -Infinity;
    this.thickness = s.thickness;
    this.muS = s.staticFriction;
    this.muK = s.kineticFriction;
    this.meshShape = this.roundedBox(s.meshClearance, s.meshEdgeRadius);
    this.edgeShape = this.roundedBox(MESH_EDGE_CLEARANCE, MESH_EDGE_CLEARANCE);
    const R = Math.max(s.meshClearance, s.meshEdgeRadius);
    this.meshReach = [
      box ? box.min[0] - R : Infinity,
      box ? this.boxBottom - R : Infinity,
      box ? box.min[2] - R : Infinity,
      box ? box.max[0] + R : -Infinity,
      box ? box.max[1] + R : -Infinity,
      box ? box.max[2] + R : -Infinity,
      this.floorY + MESH_FLOOR_CLEARANCE,
    ];
  }

  // -------------------------------------------------------------------------
  // The particles

  /** Push the point t out of the box grown by the thickness and to the thickness above the floor, in place (the grab's target). */
  pushOut(t: number[]): void {
    const clear = this.thickness;
    if (t[1] < this.floorY + clear) t[1] = this.floorY + clear;
    const box = this.box;
    if (!box) return;
    const [x0, , z0] = box.min;
    const y0 = this.boxBottom;
    const [x1, y1, z1] = box.max;
    const r = clear;
    if (!(t[0] > x0 - r && t[0] < x1 + r && t[1] > y0 - r && t[1] < y1 + r && t[2] > z0 - r && t[2] < z1 + r)) return;
    // Out through the nearest face of the grown box (the top on a tie).
    const d = [t[0] - (x0 - r), x1 + r - t[0], t[1] - (y0 - r), y1 + r - t[1], t[2] - (z0 - r), z1 + r - t[2]];
    let best = 3;
    for (let f = 0; f < 6; f++) if (d[f] < d[best]) best = f;
    const axis = best >> 1;
    t[axis] += best & 1 ? d[best] : -d[best];
  }

  /**
   * Box and floor contacts with friction for every particle (positions x, where they were at the
   * substep's start p, inverse masses w: the pinned ones, 0, are left), after a substep's constraints.
   */
  collide(x: Float32Array, p: Float32Array, w: Float32Array): void {
    const count = w.length;
    const r = this.thickness;
    const muS = this.muS;
    const muK = this.muK;
    const floor = this.floorY + r;
    const box = this.box;
    const bx0 = box ? box.min[0] : 0;
    const by0 = this.boxBottom;
    const bz0 = box ? box.min[2] : 0;
    const bx1 = box ? box.max[0] : 0;
    const by1 = box ? box.max[1] : 0;
    const bz1 = box ? box.max[2] : 0;
    const n = this.normal;
    for (let i = 0, i3 = 0; i < count; i++, i3 += 3) {
      if (w[i] === 0) continue;
      let px = x[i3];
      let py = x[i3 + 1];
      let pz = x[i3 + 2];
      let touched = false;
      // Floor.
      if (py < floor) {
        const depth = floor - py;
        py = floor;
        touched = true;
        const tx = px - p[i3];
        const tz = pz - p[i3 + 2];
        const tl = Math.sqrt(tx * tx + tz * tz);
        if (tl < muS * depth) {
          px = p[i3];
          pz = p[i3 + 2];
        } else if (tl > 0) {
          const k = Math.min(1, (muK * depth) / tl);
          px -= k * tx;
          pz -= k * tz;
        }
      }
      // Box: a cuboid inflated by r with rounded edges.
      if (box && px > bx0 - r && px < bx1 + r && py > by0 - r && py < by1 + r && pz > bz0 - r && pz < bz1 + r) {
        const qx = px < bx0 ? bx0 : px > bx1 ? bx1 : px;
        const qy = py < by0 ? by0 : py > by1 ? by1 : py;
        const qz = pz < bz0 ? bz0 : pz > bz1 ? bz1 : pz;
        let nx = px - qx;
        let ny = py - qy;
        let nz = pz - qz;
        const d2 = nx * nx + ny * ny + nz * nz;
        let depth = 0;
        if (d2 > 0) {
          if (d2 < r * r) {
            const d = Math.sqrt(d2);
            nx /= d;
            ny /= d;
            nz /= d;
            depth = r - d;
          }
        } else {
          // Inside the box: out through the nearest face.
          depth = nearestFace(px, py, pz, bx0, by0, bz0, bx1, by1, bz1, n) + r;
          nx = n[0];
          ny = n[1];
          nz = n[2];
        }
        if (depth > 0) {
          touched = true;
          px += depth * nx;
          py += depth * ny;
          pz += depth * nz;
          // Friction: the substep's tangential motion.
          // Only on faces that carry the cloth's weight: the top and the upper part of its rounded
          // edges. On the vertical faces the cloth barely presses, and there the position-level
          // friction's snapping back against the bending constraints keeps a contact buzzing.
          if (ny < FRICTION_MIN_NY) {
            x[i3] = px;
            x[i3 + 1] = py;
            x[i3 + 2] = pz;
            continue;
          }
          let tx = px - p[i3];
          let ty = py - p[i3 + 1];
          let tz = pz - p[i3 + 2];
          const dn = tx * nx + ty * ny + tz * nz;
          tx -= dn * nx;
          ty -= dn * ny;
          tz -= dn * nz;
          const tl = Math.sqrt(tx * tx + ty * ty + tz * tz);
          if (tl < muS * depth) {
            px -= tx;
            py -= ty;
            pz -= tz;
          } else if (tl > 0) {
            const k = Math.min(1, (muK * depth) / tl);
            px -= k * tx;
            py -= k * ty;
            pz -= k * tz;
          }
        }
      }
      if (touched) {
        x[i3] = px;
        x[i3 + 1] = py;
        x[i3 + 2] = pz;
      }
    }
  }

  // -------------------------------------------------------------------------
  // The mesh

  /**
   * Keep a mesh vertex q out of the rounded box and above the floor. Inside, it moves along the
   * cloth's normal (F[6..8], turned to face out of the box) rather than to the nearest point
   * outside: the vertices of a patch pulled over an edge or a corner then all move the same way,
   * and the patch lifts off whole instead of splitting round the edge. g is scratch.
   */
  keepOut(q: number[], F: Float32Array, g: number[]): void {
    const floor = this.floorY + MESH_FLOOR_CLEARANCE;
    if (q[1] < floor) q[1] = floor;
    if (!this.box) return;
    let nx = F[6];
    let ny = F[7];
    let nz = F[8];
    const nl = Math.sqrt(nx * nx + ny * ny + nz * nz) || 1;
    nx /= nl;
    ny /= nl;
    nz /= nl;
    for (let iter = 0; iter < 4; iter++) {
      const dist = this.meshSdf(q[0], q[1], q[2], g);
      if (dist >= 0) return;
      // Newton along the normal (turned outwards); where the normal runs along the surface, or
      // after a few tries, straight out along the gradient.
      let dn = nx * g[0] + ny * g[1] + nz * g[2];
      if (dn < 0) {
        nx = -nx;
        ny = -ny;
        nz = -nz;
        dn = -dn;
      }
      if (dn < 0.3 || iter === 3) {
        q[0] -= dist * g[0];
        q[1] -= dist * g[1];
        q[2] -= dist * g[2];
        return;
      }
      const t = -dist / dn;
      q[0] += t * nx;
      q[1] += t * ny;
      q[2] += t * nz;
    }
  }

  /**
   * The mesh's edges (x: nu x nv vertices; the grid's edges and each quad's diagonal, as the drape
   * triangulates it) that still pass within MESH_EDGE_CLEARANCE of the box, near its edges and
   * corners, where the lattice is pulled tight over the box and the mesh's vertices lie on either
   * side of an edge: each is pushed out at its deepest point (the signed distance is convex along a
   * segment), its two ends sharing the push. Two passes.
   */
  clearMeshEdges(x: Float32Array, nu: number, nv: number): void {
    const box = this.box;
    if (!box) return;
    const count = nu * nv;
    const margin = 0.025;
    const cx = 0.5 * (box.min[0] + box.max[0]);
    const cy = 0.5 * (box.min[1] + box.max[1]);
    const cz = 0.5 * (box.min[2] + box.max[2]);
    const hx = 0.5 * (box.max[0] - box.min[0]);
    const hy = 0.5 * (box.max[1] - box.min[1]);
    const hz = 0.5 * (box.max[2] - box.min[2]);
    const near = this.nearEdge ??= new Int32Array(count);
    let m = 0;
    for (let k = 0; k < count; k++) {
      const ax = Math.abs(x[3 * k] - cx);
      const ay = Math.abs(x[3 * k + 1] - cy);
      const az = Math.abs(x[3 * k + 2] - cz);
      if (ax > hx + margin || ay > hy + margin || az > hz + margin) continue;
      const edges = (ax > hx - margin ? 1 : 0) + (ay > hy - margin ? 1 : 0) + (az > hz - margin ? 1 : 0);
      if (edges >= 2) near[m++] = k;
    }
    if (m === 0) return;
    const g = [0, 0, 0];
    const halfU = (nu - 1) / 2;
    const halfV = (nv - 1) / 2;
    this.sdfCache ??= { d: new Float32Array(count), g: new Float32Array(3 * count), stamp: new Int32Array(count), now: 0 };
    for (let pass = 0; pass < 2; pass++) {
      this.sdfCache.now++;
      for (let q = 0; q < m; q++) {
        const k = near[q];
        const i = k % nu;
        const j = (k - i) / nu;
        if (i + 1 < nu) this.clearSegment(x, k, k + 1, g);
        if (j + 1 < nv) this.clearSegment(x, k, k + nu, g);
        if (i + 1 < nu && j + 1 < nv) {
          // The drape's diagonal: a-d, or b-c where the quadrant flips it (drape.ts).
          if (i < halfU !== j < halfV) this.clearSegment(x, k + 1, k + nu, g);
          else this.clearSegment(x, k, k + nu + 1, g);
        }
      }
    }
  }

  private clearSegment(x: Float32Array, a: number, b: number, g: number[]): void {
    const E = this.edgeShape;
    const a3 = 3 * a;
    const b3 = 3 * b;
    const ax = x[a3];
    const ay = x[a3 + 1];
    const az = x[a3 + 2];
    const dx = x[b3] - ax;
    const dy = x[b3 + 1] - ay;
    const dz = x[b3 + 2] - az;
    // Skip the segments that are clear: the distance is convex along a segment, so it stays above
    // each end's tangent line; and it is 1-Lipschitz, for ends outside the box's bounds (where
    // meshSdf gives only a lower bound and no gradient).
    const exactA = this.vertexSdf(x, a);
    const exactB = this.vertexSdf(x, b);
    const cache = this.sdfCache!;
    const da = cache.d[a];
    const db = cache.d[b];
    if (!exactA || !exactB) {
      if (da + db >= Math.sqrt(dx * dx + dy * dy + dz * dz)) return;
    } else {
      const cg = cache.g;
      const sa = cg[a3] * dx + cg[a3 + 1] * dy + cg[a3 + 2] * dz; // slope of A's tangent line, t from 0 to 1
      const sb = -(cg[b3] * dx + cg[b3 + 1] * dy + cg[b3 + 2] * dz); // slope of B's, t from 1 to 0
      // The least, over t, of the larger tangent line: at an end or where they cross.
      let bound = Math.min(Math.max(da, db + sb), Math.max(da + sa, db));
      const denom = sa + sb;
      if (denom !== 0) {
        const tc = (db + sb - da) / denom;
        if (tc > 0 && tc < 1) bound = Math.min(bound, da + tc * sa);
      }
      if (bound >= 0) return;
    }
    // Golden-section search for the deepest point.
    let lo = 0;
    let hi = 1;
    const phi = 0.6180339887;
    let t1 = hi - phi * (hi - lo);
    let t2 = lo + phi * (hi - lo);
    let f1 = this.meshSdf(ax + t1 * dx, ay + t1 * dy, az + t1 * dz, g, E);
    let f2 = this.meshSdf(ax + t2 * dx, ay + t2 * dy, az + t2 * dz, g, E);
    for (let it = 0; it < 8; it++) {
      if (f1 < f2) {
        hi = t2;
        t2 = t1;
        f2 = f1;
        t1 = hi - phi * (hi - lo);
        f1 = this.meshSdf(ax + t1 * dx, ay + t1 * dy, az + t1 * dz, g, E);
      } else {
        lo = t1;
        t1 = t2;
        f1 = f2;
        t2 = lo + phi * (hi - lo);
        f2 = this.meshSdf(ax + t2 * dx, ay + t2 * dy, az + t2 * dz, g, E);
      }
    }
    const t = 0.5 * (lo + hi);
    const d = this.meshSdf(ax + t * dx, ay + t * dy, az + t * dz, g, E);
    if (!(d < 0)) return;
    const w = (1 - t) * (1 - t) + t * t;
    const sa = (-d * (1 - t)) / w;
    const sb = (-d * t) / w;
    x[a3] += sa * g[0];
    x[a3 + 1] += sa * g[1];
    x[a3 + 2] += sa * g[2];
    x[b3] += sb * g[0];
    x[b3 + 1] += sb * g[1];
    x[b3 + 2] += sb * g[2];
    cache.stamp[a] = cache.stamp[b] = 0;
  }

  /**
   * Mesh vertex k's distance to the box grown by MESH_EDGE_CLEARANCE and its gradient, into the
   * cache (once a pass); false where the vertex is far enough out that only a lower bound is known.
   */
  private vertexSdf(x: Float32Array, k: number): boolean {
    const cache = this.sdfCache!;
    if (cache.stamp[k] !== cache.now) {
      const g = this.gradA;
      g[0] = NaN;
      cache.d[k] = this.meshSdf(x[3 * k], x[3 * k + 1], x[3 * k + 2], g, this.edgeShape, 0.05);
      cache.g[3 * k] = g[0];
      cache.g[3 * k + 1] = g[1];
      cache.g[3 * k + 2] = g[2];
      cache.stamp[k] = cache.now;
    }
    return !Number.isNaN(cache.g[3 * k]);
  }

  /**
   * Signed distance from (px, py, pz) to a rounded box `shape` (roundedBox: by default the mesh's,
   * see meshEdgeRadius), with its gradient (unit) in g; further than `reach` outside the box's
   * bounds, a positive lower bound of it (g untouched).
   */
  private meshSdf(px: number, py: number, pz: number, g: number[], shape: Float64Array = this.meshShape, reach = 0): number {
    const x0 = shape[0];
    const y0 = shape[1];
    const z0 = shape[2];
    const x1 = shape[3];
    const y1 = shape[4];
    const z1 = shape[5];
    const R = shape[6];
    // Outside the rounded box's bounds: how far outside them (a lower bound of the distance).
    let ex = x0 - R - px;
    if (px - x1 - R > ex) ex = px - x1 - R;
    if (y0 - R - py > ex) ex = y0 - R - py;
    if (py - y1 - R > ex) ex = py - y1 - R;
    if (z0 - R - pz > ex) ex = z0 - R - pz;
    if (pz - z1 - R > ex) ex = pz - z1 - R;
    if (ex >= reach) return ex;
    const cx = px < x0 ? x0 : px > x1 ? x1 : px;
    const cy = py < y0 ? y0 : py > y1 ? y1 : py;
    const cz = pz < z0 ? z0 : pz > z1 ? z1 : pz;
    const gx = px - cx;
    const gy = py - cy;
    const gz = pz - cz;
    const d2 = gx * gx + gy * gy + gz * gz;
    if (d2 > 0) {
      const d = Math.sqrt(d2);
      g[0] = gx / d;
      g[1] = gy / d;
      g[2] = gz / d;
      return d - R;
    }
    // Inside the inner box: the nearest face.
    return -nearestFace(px, py, pz, x0, y0, z0, x1, y1, z1, g) - R;
  }

  /**
   * The box grown by `clear` with its edges and corners rounded to `radius` (>= clear), for
   * meshSdf: its inner box (shrunk by radius - clear: min x y z, max x y z) and the radius.
   */
  private roundedBox(clear: number, radius: number): Float64Array {
    const box = this.box;
    const R = Math.max(clear, radius);
    const s = R - clear;
    if (!box) return new Float64Array([Infinity, Infinity, Infinity, -Infinity, -Infinity, -Infinity, R]);
    return new Float64Array([box.min[0] + s, this.boxBottom + s, box.min[2] + s, box.max[0] - s, box.max[1] - s, box.max[2] - s, R]);
  }
}
