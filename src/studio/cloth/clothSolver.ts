/**
 * The drape's cloth as a simulation: extended position-based dynamics (XPBD, Macklin, Müller &
 * Chentanez 2016) in the "small steps" form (Macklin et al. 2019: many substeps of one constraint
 * pass each, the Lagrange multipliers starting from zero every substep). Pure TypeScript on typed
 * arrays: no DOM, no three, so it runs in a Worker, on the main thread or in Node alike.
 *
 * Why hand-written and not a library. Of what the npm registry offers, only Bullet (ammo.js, an
 * Emscripten port whose npm package has not moved in years) and Jolt (jolt-physics) have soft
 * bodies; Rapier and cannon-es have none (cannon-es's distance constraints would be a slower,
 * iterative version of what is here). Either soft-body engine is a multi-megabyte WASM module with
 * an async start, a rigid-body world to set up around one cloth and one box, and copies across the
 * WASM boundary every frame, to run the same kind of position-based solver that fits in these few
 * files, and neither would know the drape's grid, its rest shape or its mesh. One regular grid,
 * one cuboid and a floor need none of a general engine: the constraints are laid out from the grid
 * directly (no index arrays), the box and floor are closed-form, and the inner loops are plain
 * arithmetic.
 *
 * The pieces. This file is the solver: its options, the step (substeps of predict, constraints,
 * contacts, velocities), the grab, the wind's clock and sleep. Around it: clothLattice.ts, the
 * lattice of particles under the mesh, its rest shape, and how the mesh follows it;
 * clothConstraints.ts, the distance constraints and their projection; clothForces.ts, the breeze
 * and the internal damping; clothObstacles.ts, the box and the floor (the particles' contacts, the
 * mesh's clearance); clothNormals.ts, the mesh's normals and tangents.
 *
 * Two grids. The particles sit on a lattice over the flat cloth, by default every other vertex of
 * the mesh's grid (`simStride` 2; 1 puts a particle on every vertex): a finer lattice sags further
 * for the same substeps and costs more (clothLattice.ts). The mesh's vertices follow the lattice,
 * each its cell's interpolation plus its own rest offset carried in the lattice's local frame, so
 * that at rest the mesh is exactly the drape it was given and, moved, its fine detail rides along;
 * they are then kept out of the box and above the floor: geometry, no dynamics (clothObstacles.ts).
 *
 * The model:
 * - particles: equal masses; the grabbed one is kinematic (inverse mass 0), moved towards the
 *   target at most 6 m/s;
 * - distance constraints on the lattice: structural (its edges, inextensible), shear (both
 *   diagonals of each cell), bending (distance-2 neighbours along u and v) and long-range bending
 *   (neighbours about 13 cm apart along u and v), all but the structural ones compliant. Stretch
 *   and shear rest lengths come from the flat cloth (lattice spacing in metres), except where the
 *   given drape is longer (its folds are pushed outwards, stretching it a few percent across them
 *   near the hem): there the drape's length is kept, so that the cloth does not start by pulling
 *   its folds flat. Bending rest lengths are the drape's: the cloth has a "set", like a pressed
 *   fabric. Without it the closed-form corner cones, which stand on their tips and which gravity
 *   alone would not hold up, slump by 10 to 20 cm at once; the long-range ones hold them (and the
 *   drape as a whole) where one pass a substep of short ones cannot. A cloth dragged about and let
 *   go therefore falls back to much the shape it had. The compliances are not lower than they are
 *   because nearly rigid constraints that conflict (a grid with both diagonals is over-constrained)
 *   leave a residual that the velocity update turns into a buzz;
 * - gravity, a global velocity damping, an internal damping (each step every particle's velocity
 *   moves a little towards its neighbours': it kills the zig-zag modes that contacts and stiff
 *   constraints leave at the lattice's scale and barely touches smooth motion), and, when
 *   `setWind(true)`, a breeze whose heading swings slowly and whose strength travels across the
 *   cloth as a wave, pressing along each particle's normal (the usual aerodynamic approximation for
 *   cloth: force ~ ((wind - v) . n) n): the leeward sides lift and ripple, the windward ones press
 *   on the box, the level top is left alone;
 * - collisions, per particle, with the box (a cuboid kept `thickness` away: a rounded box; a box on
 *   the floor has no bottom face) and the floor, with Coulomb friction at the position level on the
 *   floor and on the box's top and the upper half of its rounded edges (a contact's tangential
 *   motion in a substep is cancelled while within mu_s times the penetration, else cut by mu_k
 *   times it): what holds the cloth on the box top and round its edges (the capstan effect). The
 *   box's vertical faces have none: the hanging cloth barely presses on them, and there the
 *   friction's snapping back against the bending constraints kept a contact buzzing;
 * - sleep: once every particle has stayed put (slower than `sleepSpeed` and within `sleepDistance`
 *   of where it was) for `sleepSteps` steps, the solver stops (`asleep`, step() does nothing) until
 *   a grab, the wind or a reset wakes it. A NaN (never seen) resets the cloth rather than draw it.
 *
 * Not modelled: self-collision (a cloth dragged over itself passes through itself).
 */
import { buildFamilies, familyCounts, solveFamily, type Family } from './clothConstraints.ts';
import { smoothVelocities, windAccelerations } from './clothForces.ts';
import { buildUpsampling, sampleMesh, upsample, type Upsampling } from './clothLattice.ts';
import { gridNormals, gridTangents } from './clothNormals.ts';
import { ClothObstacles, type ClothBox } from './clothObstacles.ts';

export type { ClothBox } from './clothObstacles.ts';
export { gridNormals } from './clothNormals.ts';

export interface ClothSolverOptions {
  /** Initial positions of the mesh, x y z per vertex, row-major: vertex (i, j) at j * (segmentsU + 1) + i. Copied. */
  positions: ArrayLike<number>;
  /** Quads along u (vertices along u = segmentsU + 1). */
  segmentsU: number;
  /** Quads along v (vertices along v = segmentsV + 1). */
  segmentsV: number;
  /** Flat-cloth distance between neighbouring vertices along u, metres. */
  spacingU: number;
  /** Flat-cloth distance between neighbouring vertices along v, metres. */
  spacingV: number;
  /** The box the cloth lies on; null for none. */
  box: ClothBox | null;
  /** Height of the floor; -Infinity for none. */
  floorY: number;
  /** Mesh vertices per lattice spacing (default 2; 1: a particle on every vertex). */
  simStride?: number;
  /** Distance kept between the particles and the box or floor, metres (default 0.004). */
  thickness?: number;
  /** Distance the mesh's own vertices are kept from the box's faces and the floor, metres (default 0.0045; the drape keeps 0.005). */
  meshClearance?: number;
  /**
   * Radius the box's edges and corners are rounded to for the mesh's vertices (default 0.0095).
   * Rounder than the particles' contact, so that a triangle between two vertices on either side of
   * an edge (about 1 cm apart) passes outside the edge rather than through it: with the drape's 5 mm
   * clearance over the faces this keeps 2.4 mm over the edges (the drape's own wrap keeps 2.1) and
   * 0.8 mm over the corners.
   */
  meshEdgeRadius?: number;
  /** Substeps per step (default 10). */
  substeps?: number;
  /** Gravity, m/s^2 along -y (default 9.81). */
  gravity?: number;
  /** Velocity damping, 1/s (default 2). */
  damping?: number;
  /** Internal damping: the share of its neighbours' mean velocity each particle takes each step (default 0.3). */
  velocitySmoothing?: number;
  /** Static and kinetic friction coefficients (defaults 1 and 0.8). */
  staticFriction?: number;
  kineticFriction?: number;
  /** Compliances (XPBD alpha, per unit particle mass): shear (default 2e-6) and bending (default 2e-5). */
  shearCompliance?: number;
  bendCompliance?: number;
  /**
   * Long-range bending: distance constraints between particles this many lattice spacings apart
   * along u and v (default: about 13 cm, 6 spacings of the drape's lattice; 0 for none), with their
   * own compliance (default 1e-5). See the header.
   */
  longBendSpan?: number;
  longBendCompliance?: number;
  /** Stretch and shear rest lengths: 'drape' (default, see the header), 'flat' or 'initial' (the given shape's). */
  restLengths?: 'flat' | 'drape' | 'initial';
  /** Bending rest lengths: 'initial' (default, the given shape's) or 'flat'. */
  bendRest?: 'flat' | 'initial';
  /**
   * Sleep once, for sleepSteps steps (default 24), every particle has been slower than sleepSpeed
   * (m/s, default 0.05) and stayed within sleepDistance (m, default 0.003) of where it was.
   */
  sleepSpeed?: number;
  sleepSteps?: number;
  sleepDistance?: number;
  /** Peak strength of the wind (m/s^2 on a face square to it, default 9). */
  windStrength?: number;
}

const MAX_SPEED = 12; // m/s: a safety net, far above anything a drag asks for
/** The default reach of the long-range bending constraints, metres. */
const LONG_BEND_LENGTH = 0.13;

export class ClothSolver {
  /** The mesh's grid: vertices along u and v, and in all. */
  readonly nu: number;
  readonly nv: number;
  readonly count: number;
  /** The lattice of particles: along u and v, and in all. */
  readonly simNu: number;
  readonly simNv: number;
  readonly simCount: number;
  /** Vertex normals of the mesh, filled by computeNormals(). */
  readonly normals: Float32Array;
  /** Simulated time, seconds. */
  time = 0;
  /** Steps taken (not counting calls while asleep). */
  steps = 0;
  /** Largest particle speed in the last step, m/s. */
  maxSpeed = 0;

  private readonly mesh: Float32Array;
  private readonly meshRest: Float32Array;
  private readonly up: Upsampling | null;
  private meshStale = false;
  private velScratch: Float32Array | null = null;
  private readonly smoothing: number;
  private normalsStale = true;

  private readonly x: Float32Array;
  private readonly rest: Float32Array;
  private readonly prev: Float32Array;
  private readonly vel: Float32Array;
  private readonly invMass: Float32Array;
  private readonly simNormals: Float32Array;
  private readonly families: Family[];
  /** The box and the floor. */
  private readonly obstacles: ClothObstacles;

  private readonly substeps: number;
  private readonly gravity: number;
  private readonly damping: number;
  private readonly sleepSpeed: number;
  private readonly sleepSteps: number;
  private readonly sleepDistance: number;
  private calmFrom: Float32Array | null = null;
  private readonly windStrength: number;

  private grabbed = -1;
  private grabbedMesh = -1;
  private grabFrom = [0, 0, 0];
  private grabTo = [0, 0, 0];
  private grabTarget = [0, 0, 0];
  private grabOffset = [0, 0, 0];
  private wind = false;
  private windTime = 0;
  private windAcc: Float32Array | null = null;
  private calmSteps = 0;
  private sleeping = false;

  constructor(opts: ClothSolverOptions) {
    const { segmentsU, segmentsV } = opts;
    if (!Number.isInteger(segmentsU) || !Number.isInteger(segmentsV) || segmentsU < 2 || segmentsV < 2) {
      throw new RangeError(`ClothSolver: segments must be integers >= 2, got ${segmentsU} x ${segmentsV}`);
    }
    if (!(opts.spacingU > 0) || !(opts.spacingV > 0)) throw new RangeError('ClothSolver: spacings must be positive');
    this.nu = segmentsU + 1;
    this.nv = segmentsV + 1;
    this.count = this.nu * this.nv;
    if (opts.positions.length !== 3 * this.count) {
      throw new RangeError(`ClothSolver: ${opts.positions.length / 3} positions for a ${this.nu} x ${this.nv} grid`);
    }
    for (let k = 0; k < opts.positions.length; k++) {
      if (!Number.isFinite(opts.positions[k])) throw new RangeError('ClothSolver: the positions must be finite');
    }
    const stride = opts.simStride ?? 2;
    if (!(stride >= 1) || !Number.isFinite(stride)) throw new RangeError(`ClothSolver: bad simStride ${stride}`);
    this.meshRest = Float32Array.from(opts.positions);
    this.mesh = Float32Array.from(opts.positions);
    this.normals = new Float32Array(3 * this.count);

    // The lattice.
    const cu = Math.max(2, Math.ceil(segmentsU / stride));
    const cv = Math.max(2, Math.ceil(segmentsV / stride));
    const same = cu === segmentsU && cv === segmentsV;
    this.simNu = cu + 1;
    this.simNv = cv + 1;
    this.simCount = this.simNu * this.simNv;
    this.rest = same ? Float32Array.from(opts.positions) : sampleMesh(this.meshRest, this.nu, this.nv, cu, cv);
    this.x = same ? this.mesh : Float32Array.from(this.rest); // stride 1: the mesh is the lattice
    this.prev = Float32Array.from(this.rest);
    this.vel = new Float32Array(3 * this.simCount);
    this.invMass = new Float32Array(this.simCount).fill(1);
    this.simNormals = new Float32Array(3 * this.simCount);

    this.obstacles = new ClothObstacles({
      box: opts.box,
      floorY: opts.floorY,
      thickness: opts.thickness ?? 0.004,
      meshClearance: opts.meshClearance ?? 0.0045,
      meshEdgeRadius: opts.meshEdgeRadius ?? 0.0095,
      staticFriction: opts.staticFriction ?? 1,
      kineticFriction: opts.kineticFriction ?? 0.8,
    });
    this.substeps = Math.max(1, Math.round(opts.substeps ?? 10));
    this.gravity = opts.gravity ?? 9.81;
    this.damping = opts.damping ?? 2;
    this.sleepSpeed = opts.sleepSpeed ?? 0.05;
    this.sleepSteps = opts.sleepSteps ?? 24;
    this.sleepDistance = opts.sleepDistance ?? 0.003;
    this.windStrength = opts.windStrength ?? 9;
    this.smoothing = Math.min(1, Math.max(0, opts.velocitySmoothing ?? 0.3));
    const su = (opts.spacingU * segmentsU) / cu;
    const sv = (opts.spacingV * segmentsV) / cv;
    this.families = buildFamilies(this.rest, this.simNu, this.simNv, su, sv, {
      restLengths: opts.restLengths ?? 'drape',
      bendRest: opts.bendRest ?? 'initial',
      shearCompliance: opts.shearCompliance ?? 2e-6,
      bendCompliance: opts.bendCompliance ?? 2e-5,
      longBend: Math.max(0, Math.round(opts.longBendSpan ?? LONG_BEND_LENGTH / Math.min(su, sv))),
      longBendCompliance: opts.longBendCompliance ?? 1e-5,
    });
    this.up = same ? null : buildUpsampling(this.meshRest, this.nu, this.nv, this.rest, cu, cv);
  }

  /** The mesh's current positions, x y z per vertex (live: read, never write). */
  get positions(): Float32Array {
    if (this.meshStale) this.syncMesh();
    return this.mesh;
  }

  /** The mesh's initial positions (read, never write). */
  get restPositions(): Float32Array {
    return this.meshRest;
  }

  /** Whether the solver has stopped (nothing moves; step() does nothing until woken). */
  get asleep(): boolean {
    return this.sleeping;
  }

  /** The grabbed mesh vertex, or -1. */
  get grabbedVertex(): number {
    return this.grabbedMesh;
  }

  get windOn(): boolean {
    return this.wind;
  }

  /** Number of constraints of each kind (structural, shear, bending). */
  get constraintCounts(): { structural: number; shear: number; bending: number } {
    return familyCounts(this.families);
  }

  /** The lattice particle that moves mesh vertex `vertex` most (the nearest in the flat cloth). */
  particleOf(vertex: number): number {
    const i = vertex % this.nu;
    const j = (vertex - i) / this.nu;
    const I = Math.round((i * (this.simNu - 1)) / (this.nu - 1));
    const J = Math.round((j * (this.simNv - 1)) / (this.nv - 1));
    return J * this.simNu + I;
  }

  /** Restart the simulation; it runs until it settles again. */
  wake(): void {
    this.sleeping = false;
    this.calmSteps = 0;
  }

  /** Pin mesh vertex `vertex` (through its particle) and move it towards `target` (x, y, z), from the next step on. */
  grab(vertex: number, target: ArrayLike<number>): void {
    if (!Number.isInteger(vertex) || vertex < 0 || vertex >= this.count) throw new RangeError(`ClothSolver.grab: no vertex ${vertex}`);
    if (this.grabbed >= 0) this.invMass[this.grabbed] = 1;
    const p = this.particleOf(vertex);
    this.grabbed = p;
    this.grabbedMesh = vertex;
    this.invMass[p] = 0;
    const x = this.x;
    this.grabTo = [x[3 * p], x[3 * p + 1], x[3 * p + 2]];
    // The particle keeps its offset from the vertex (its cell's interpolation and the drape's
    // detail), so that the vertex, not the particle, goes where the target says.
    const m = this.positions;
    this.grabOffset = [x[3 * p] - m[3 * vertex], x[3 * p + 1] - m[3 * vertex + 1], x[3 * p + 2] - m[3 * vertex + 2]];
    this.vel[3 * p] = this.vel[3 * p + 1] = this.vel[3 * p + 2] = 0;
    this.moveGrab(target);
    this.wake();
  }

  /** Move the grab's target (ignored when nothing is grabbed, or when not finite). */
  moveGrab(target: ArrayLike<number>): void {
    if (this.grabbed < 0) return;
    const o = this.grabOffset;
    const t = [target[0] + o[0], target[1] + o[1], target[2] + o[2]];
    if (!Number.isFinite(t[0]) || !Number.isFinite(t[1]) || !Number.isFinite(t[2])) return;
    this.obstacles.pushOut(t);
    this.grabTarget = t;
    this.wake();
  }

  /** Let go: the grabbed vertex falls with the rest. */
  release(): void {
    if (this.grabbed < 0) return;
    this.invMass[this.grabbed] = 1;
    this.grabbed = -1;
    this.grabbedMesh = -1;
    this.wake();
  }

  /** Turn the breeze on or off. */
  setWind(on: boolean): void {
    if (on === this.wind) return;
    this.wind = on;
    this.wake();
  }

  /** Back to the initial shape, at rest, nothing grabbed; asleep unless the wind blows. */
  reset(): void {
    this.x.set(this.rest);
    this.prev.set(this.rest);
    this.vel.fill(0);
    if (this.grabbed >= 0) this.invMass[this.grabbed] = 1;
    this.grabbed = -1;
    this.grabbedMesh = -1;
    this.maxSpeed = 0;
    this.mesh.set(this.meshRest);
    this.meshStale = false;
    this.normalsStale = true;
    this.calmSteps = 0;
    this.sleeping = !this.wind;
  }

  /** Advance by dt seconds (one step of `substeps` substeps; dt is capped at 1/20 s). Returns false when asleep. */
  step(dt: number): boolean {
    if (this.sleeping || !(dt > 0)) return false;
    dt = Math.min(dt, 1 / 20);
    const n = this.substeps;
    const h = dt / n;
    const g = this.gravity;
    const x = this.x;
    const p = this.prev;
    const v = this.vel;
    const w = this.invMass;
    const count = this.simCount;
    const damp = Math.exp(-this.damping * h);

    let windAcc: Float32Array | null = null;
    if (this.wind) {
      this.windTime += dt;
      windAcc = windAccelerations(x, v, this.simNu, this.simNv, this.windTime, this.windStrength, this.simNormals, (this.windAcc ??= new Float32Array(3 * count)));
    }

    const grabbed = this.grabbed;
    if (grabbed >= 0) {
      // The pin moves towards the target at most MAX_SPEED / 2.
      this.grabFrom = this.grabTo;
      const f = this.grabFrom;
      const t = this.grabTarget;
      const dx = t[0] - f[0];
      const dy = t[1] - f[1];
      const dz = t[2] - f[2];
      const len = Math.sqrt(dx * dx + dy * dy + dz * dz);
      const maxMove = 0.5 * MAX_SPEED * dt;
      const k = len > maxMove ? maxMove / len : 1;
      this.grabTo = [f[0] + k * dx, f[1] + k * dy, f[2] + k * dz];
    }

    const ih = 1 / h;
    const ih2 = ih * ih;
    for (let s = 0; s < n; s++) {
      // Predict.
      for (let i = 0, i3 = 0; i < count; i++, i3 += 3) {
        p[i3] = x[i3];
        p[i3 + 1] = x[i3 + 1];
        p[i3 + 2] = x[i3 + 2];
        if (w[i] === 0) continue;
        let vx = v[i3] * damp;
        let vy = (v[i3 + 1] - g * h) * damp;
        let vz = v[i3 + 2] * damp;
        if (windAcc) {
          vx += windAcc[i3] * h;
          vy += windAcc[i3 + 1] * h;
          vz += windAcc[i3 + 2] * h;
        }
        x[i3] += vx * h;
        x[i3 + 1] += vy * h;
        x[i3 + 2] += vz * h;
      }
      if (grabbed >= 0) {
        const k = (s + 1) / n;
        const f = this.grabFrom;
        const t = this.grabTo;
        const g3 = 3 * grabbed;
        x[g3] = f[0] + k * (t[0] - f[0]);
        x[g3 + 1] = f[1] + k * (t[1] - f[1]);
        x[g3 + 2] = f[2] + k * (t[2] - f[2]);
      }
      // Constraints: one Gauss-Seidel pass, always in the same order (alternating the order between
      // substeps leaves a different residual each substep, which the velocity update turns into jitter).
      for (const f of this.families) solveFamily(f, x, w, this.simNu, f.compliance * ih2);
      this.obstacles.collide(x, p, w);
      // Velocities.
      for (let i3 = 0; i3 < 3 * count; i3 += 3) {
        v[i3] = (x[i3] - p[i3]) * ih;
        v[i3 + 1] = (x[i3 + 1] - p[i3 + 1]) * ih;
        v[i3 + 2] = (x[i3 + 2] - p[i3 + 2]) * ih;
      }
    }

    if (this.smoothing > 0) smoothVelocities(v, w, this.simNu, this.simNv, this.smoothing, (this.velScratch ??= new Float32Array(v.length)));
    // Speeds: the safety clamp, NaN recovery and sleep.
    let max2 = 0;
    let bad = false;
    const cap2 = MAX_SPEED * MAX_SPEED;
    for (let i = 0, i3 = 0; i < count; i++, i3 += 3) {
      const s2 = v[i3] * v[i3] + v[i3 + 1] * v[i3 + 1] + v[i3 + 2] * v[i3 + 2];
      if (!(s2 <= cap2)) {
        if (Number.isNaN(s2)) {
          bad = true;
          break;
        }
        const k = MAX_SPEED / Math.sqrt(s2);
        v[i3] *= k;
        v[i3 + 1] *= k;
        v[i3 + 2] *= k;
      }
      if (s2 > max2 && w[i] !== 0) max2 = s2;
    }
    this.time += dt;
    this.steps++;
    this.meshStale = true;
    this.normalsStale = true;
    if (bad) {
      // Never expected; should the state ever break, start over rather than draw NaNs.
      this.reset();
      this.wake();
      return true;
    }
    this.maxSpeed = Math.min(MAX_SPEED, Math.sqrt(max2));
    // Sleep once every particle has stayed within sleepDistance of where it was sleepSteps steps
    // ago, never faster than sleepSpeed: a cloth that only buzzes in place (a contact, a fold
    // through itself) sleeps as well as one that has stopped.
    if (this.grabbed < 0 && !this.wind && this.maxSpeed < this.sleepSpeed) {
      const calm = (this.calmFrom ??= new Float32Array(x.length));
      if (this.calmSteps === 0) {
        calm.set(x);
        this.calmSteps = 1;
      } else {
        let far = false;
        const d2 = this.sleepDistance * this.sleepDistance;
        for (let i3 = 0; i3 < 3 * count; i3 += 3) {
          const dx = x[i3] - calm[i3];
          const dy = x[i3 + 1] - calm[i3 + 1];
          const dz = x[i3 + 2] - calm[i3 + 2];
          if (dx * dx + dy * dy + dz * dz > d2) {
            far = true;
            break;
          }
        }
        if (far) this.calmSteps = 0;
        else if (++this.calmSteps >= this.sleepSteps) {
          this.sleeping = true;
          v.fill(0);
        }
      }
    } else {
      this.calmSteps = 0;
    }
    return true;
  }

  /** Vertex normals of the mesh (central differences on its grid), into `out` (default this.normals). */
  computeNormals(out: Float32Array = this.normals): Float32Array {
    if (out === this.normals && !this.normalsStale && !this.meshStale) return out;
    gridNormals(this.positions, this.nu, this.nv, out);
    if (out === this.normals) this.normalsStale = false;
    return out;
  }

  /**
   * The mesh's tangents along +u with the uv handedness in w (as three's computeTangents gives: +1
   * where normal x tangent runs along +v), into `out` (4 per vertex), from central differences.
   */
  computeTangents(out: Float32Array, normals: Float32Array = this.computeNormals()): Float32Array {
    return gridTangents(this.positions, this.nu, this.nv, normals, out);
  }

  /** The mesh from the lattice (simStride > 1): interpolation, the rest detail in the local frame, the push out. */
  private syncMesh(): void {
    this.meshStale = false;
    if (!this.up) return; // the mesh is the lattice, kept out of the box by the contacts
    upsample(this.up, this.x, this.simNu, this.simNv, this.mesh, this.obstacles);
    this.obstacles.clearMeshEdges(this.mesh, this.nu, this.nv);
  }
}

/** The drape scene's solver options from its layout (drapeLayout) and grid, without three. */
export function drapeSolverOptions(
  positions: ArrayLike<number>,
  segmentsU: number,
  segmentsV: number,
  layout: { clothSize: number; boxWidth: number; boxHeight: number; boxDepth: number },
): ClothSolverOptions {
  const hw = layout.boxWidth / 2;
  const hd = layout.boxDepth / 2;
  return {
    positions,
    segmentsU,
    segmentsV,
    spacingU: layout.clothSize / segmentsU,
    spacingV: layout.clothSize / segmentsV,
    box: { min: [-hw, 0, -hd], max: [hw, layout.boxHeight, hd] },
    floorY: 0,
  };
}
