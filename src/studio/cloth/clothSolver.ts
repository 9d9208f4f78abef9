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
 * WASM boundary every frame, to run the same kind of position-based solver that fits in this file,
 * and neither would know the drape's grid, its rest shape or its mesh. One regular grid, one cuboid
 * and a floor need none of a general engine: the constraints are laid out from the grid directly
 * (no index arrays), the box and floor are closed-form, and the inner loops are plain arithmetic.
 *
 * Two grids. The particles sit on a lattice over the flat cloth, by default every other vertex of
 * the mesh's grid (`simStride` 2: 76 x 64 particles for the drape's 150 x 126 vertices; 1 puts a
 * particle on every vertex). With one constraint pass per substep, how far a hanging cloth sags
 * grows with the square of the particles along it and the cost with their number: on the full
 * grid the drape's corners sag more than twice as far for the same substeps, at twice the cost or
 * more. The mesh's vertices follow the lattice: each is the bilinear interpolation of its lattice
 * cell plus its own offset from that interpolation in the rest shape, carried in the lattice's
 * local frame (interpolated from the lattice vertices' frames, so it is continuous). At rest the
 * mesh is exactly the drape it was given, with every fine fold and the tight wrap over the box's
 * edges; moved, that detail rides along. The vertices are then kept out of the box (a rounded box,
 * each vertex moved along the cloth's normal, then the mesh's edges that still cut the box near
 * its edges and corners pushed out) and above the floor: geometry, no dynamics.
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

/** A cuboid, axis-aligned, metres. */
export interface ClothBox {
  min: readonly [number, number, number];
  max: readonly [number, number, number];
}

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

/**
 * A family of distance constraints on the lattice: particle a = j * nu + i to a + offset, for i in
 * [i0, i1) and j in [j0, j1), rest lengths row-major, one compliance.
 */
interface Family {
  offset: number;
  i0: number;
  i1: number;
  j0: number;
  j1: number;
  rest: Float32Array;
  compliance: number;
}

/** How the mesh follows the lattice (simStride > 1). */
interface Upsampling {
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

const MAX_SPEED = 12; // m/s: a safety net, far above anything a drag asks for
/** How far the mesh's vertices are kept above the floor (the drape's floorLift). */
const MESH_FLOOR_CLEARANCE = 0.002;
/** The default reach of the long-range bending constraints, metres. */
const LONG_BEND_LENGTH = 0.13;
/** How far the mesh's triangle edges are kept from the box itself (its vertices: meshClearance, meshEdgeRadius), metres. */
const MESH_EDGE_CLEARANCE = 0.0015;
/** Box contacts whose normal's y is below this have no friction (see collide). */
const FRICTION_MIN_NY = 0.3;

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
  private readonly gradA = [0, 0, 0];
  /** The rounded boxes of meshSdf: the mesh's vertices', and its edges' (roundedBox). */
  private readonly meshShape: Float64Array;
  private readonly edgeShape: Float64Array;
  /** Scratch for clearMeshEdges: each vertex's distance and gradient, valid where stamp = now. */
  private sdfCache: { d: Float32Array; g: Float32Array; stamp: Int32Array; now: number } | null = null;
  /** Scratch: mesh vertices near the box's edges. */
  private nearEdge: Int32Array | null = null;
  private normalsStale = true;

  private readonly x: Float32Array;
  private readonly rest: Float32Array;
  private readonly prev: Float32Array;
  private readonly vel: Float32Array;
  private readonly invMass: Float32Array;
  private readonly simNormals: Float32Array;
  private readonly families: Family[];

  private readonly box: ClothBox | null;
  private readonly boxBottom: number;
  private readonly floorY: number;
  private readonly thickness: number;
  private readonly meshClearance: number;
  private readonly meshEdgeRadius: number;
  private readonly substeps: number;
  private readonly gravity: number;
  private readonly damping: number;
  private readonly muS: number;
  private readonly muK: number;
  private readonly sleepSpeed: number;
  private readonly sleepSteps: number;
  private readonly sleepDistance: number;
  private calmFrom: Float32Array | null = null;
  private readonly windStrength: number;

  private readonly longBend: number;
  private readonly longBendCompliance: number;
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
    this.rest = same ? Float32Array.from(opts.positions) : this.sampleMesh(cu, cv);
    this.x = same ? this.mesh : Float32Array.from(this.rest); // stride 1: the mesh is the lattice
    this.prev = Float32Array.from(this.rest);
    this.vel = new Float32Array(3 * this.simCount);
    this.invMass = new Float32Array(this.simCount).fill(1);
    this.simNormals = new Float32Array(3 * this.simCount);

    this.box = opts.box;
    this.floorY = opts.floorY;
    // A box standing on the floor has no bottom face to push the cloth through.
    this.boxBottom = opts.box && opts.box.min[1] > opts.floorY + 1e-6 ? opts.box.min[1] : -Infinity;
    this.thickness = opts.thickness ?? 0.004;
    this.meshClearance = opts.meshClearance ?? 0.0045;
    this.meshEdgeRadius = opts.meshEdgeRadius ?? 0.0095;
    this.meshShape = this.roundedBox(this.meshClearance, this.meshEdgeRadius);
    this.edgeShape = this.roundedBox(MESH_EDGE_CLEARANCE, MESH_EDGE_CLEARANCE);
    this.substeps = Math.max(1, Math.round(opts.substeps ?? 10));
    this.gravity = opts.gravity ?? 9.81;
    this.damping = opts.damping ?? 2;
    this.muS = opts.staticFriction ?? 1;
    this.muK = opts.kineticFriction ?? 0.8;
    this.sleepSpeed = opts.sleepSpeed ?? 0.05;
    this.sleepSteps = opts.sleepSteps ?? 24;
    this.sleepDistance = opts.sleepDistance ?? 0.003;
    this.windStrength = opts.windStrength ?? 9;
    this.smoothing = Math.min(1, Math.max(0, opts.velocitySmoothing ?? 0.3));
    this.longBendCompliance = opts.longBendCompliance ?? 1e-5;
    const su = (opts.spacingU * segmentsU) / cu;
    const sv = (opts.spacingV * segmentsV) / cv;
    this.longBend = Math.max(0, Math.round(opts.longBendSpan ?? LONG_BEND_LENGTH / Math.min(su, sv)));
    this.families = this.buildConstraints(su, sv, opts.restLengths ?? 'drape', opts.bendRest ?? 'initial', opts.shearCompliance ?? 2e-6, opts.bendCompliance ?? 2e-5);
    this.up = same ? null : this.buildUpsampling(cu, cv);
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
    const n = (k: number) => this.families[k].rest.length;
    let bending = 0;
    for (let k = 4; k < this.families.length; k++) bending += n(k);
    return { structural: n(0) + n(1), shear: n(2) + n(3), bending };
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
    this.pushOut(t, this.thickness);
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
      windAcc = this.windAccelerations();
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
      for (const f of this.families) this.solveFamily(f, f.compliance * ih2);
      this.collide();
      // Velocities.
      for (let i3 = 0; i3 < 3 * count; i3 += 3) {
        v[i3] = (x[i3] - p[i3]) * ih;
        v[i3 + 1] = (x[i3 + 1] - p[i3 + 1]) * ih;
        v[i3 + 2] = (x[i3 + 2] - p[i3 + 2]) * ih;
      }
    }

    if (this.smoothing > 0) this.smoothVelocities(this.smoothing);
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
    const { nu, nv } = this;
    const x = this.positions;
    for (let j = 0; j < nv; j++) {
      const j0 = j > 0 ? j - 1 : j;
      const j1 = j < nv - 1 ? j + 1 : j;
      for (let i = 0; i < nu; i++) {
        const i0 = i > 0 ? i - 1 : i;
        const i1 = i < nu - 1 ? i + 1 : i;
        const a = 3 * (j * nu + i0);
        const b = 3 * (j * nu + i1);
        const c = 3 * (j0 * nu + i);
        const d = 3 * (j1 * nu + i);
        const k = j * nu + i;
        const nx = normals[3 * k];
        const ny = normals[3 * k + 1];
        const nz = normals[3 * k + 2];
        let tx = x[b] - x[a];
        let ty = x[b + 1] - x[a + 1];
        let tz = x[b + 2] - x[a + 2];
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
        const hand = bx * (x[d] - x[c]) + by * (x[d + 1] - x[c + 1]) + bz * (x[d + 2] - x[c + 2]) < 0 ? -1 : 1;
        out[4 * k] = tx;
        out[4 * k + 1] = ty;
        out[4 * k + 2] = tz;
        out[4 * k + 3] = hand;
      }
    }
    return out;
  }

  // -------------------------------------------------------------------------
  // Set-up

  /** The lattice's rest positions: the mesh sampled bilinearly at the lattice's flat-cloth points. */
  private sampleMesh(cu: number, cv: number): Float32Array {
    const { nu, nv } = this;
    const m = this.meshRest;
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

  private buildConstraints(su: number, sv: number, mode: 'flat' | 'drape' | 'initial', bendMode: 'flat' | 'initial', shearCompliance: number, bendCompliance: number): Family[] {
    const nu = this.simNu;
    const nv = this.simNv;
    const x0 = this.rest;
    const dist = (a: number, b: number) => Math.hypot(x0[3 * a] - x0[3 * b], x0[3 * a + 1] - x0[3 * b + 1], x0[3 * a + 2] - x0[3 * b + 2]);
    const family = (offset: number, i0: number, i1: number, j0: number, j1: number, flat: number, compliance: number, m: 'flat' | 'drape' | 'initial'): Family => {
      const rest = new Float32Array((i1 - i0) * (j1 - j0));
      let c = 0;
      for (let j = j0; j < j1; j++) {
        for (let i = i0; i < i1; i++) {
          const a = j * nu + i;
          const d = dist(a, a + offset);
          rest[c++] = m === 'initial' ? d : m === 'drape' ? Math.max(flat, d) : flat;
        }
      }
      return { offset, i0, i1, j0, j1, rest, compliance };
    };
    const diag = Math.hypot(su, sv);
    const L = this.longBend;
    return [
      family(1, 0, nu - 1, 0, nv, su, 0, mode),
      family(nu, 0, nu, 0, nv - 1, sv, 0, mode),
      family(nu + 1, 0, nu - 1, 0, nv - 1, diag, shearCompliance, mode),
      family(nu - 1, 1, nu, 0, nv - 1, diag, shearCompliance, mode),
      family(2, 0, nu - 2, 0, nv, 2 * su, bendCompliance, bendMode),
      family(2 * nu, 0, nu, 0, nv - 2, 2 * sv, bendCompliance, bendMode),
      ...(L > 2 && L < nu && L < nv
        ? [family(L, 0, nu - L, 0, nv, L * su, this.longBendCompliance, bendMode), family(L * nu, 0, nu, 0, nv - L, L * sv, this.longBendCompliance, bendMode)]
        : []),
    ];
  }

  private buildUpsampling(cu: number, cv: number): Upsampling {
    const { nu, nv, count } = this;
    const snu = this.simNu;
    const cell = new Int32Array(count);
    const fu = new Float32Array(count);
    const fv = new Float32Array(count);
    const detail = new Float32Array(3 * count);
    const frames = new Float32Array(9 * this.simCount);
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
    latticeFrames(this.rest, snu, this.simNv, frames);
    const m = this.meshRest;
    const P = [0, 0, 0];
    const F = new Float32Array(9);
    for (let k = 0; k < count; k++) {
      interpolate(up, this.rest, k, P, F);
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

  // -------------------------------------------------------------------------
  // The solver

  /**
   * Internal damping: each particle's velocity moves a share k towards its four neighbours' mean.
   * Smooth motion keeps its velocity; the zig-zag modes that stiff constraints and contacts leave
   * buzzing at the lattice's own scale lose a share of theirs every step.
   */
  private smoothVelocities(k: number): void {
    const nu = this.simNu;
    const nv = this.simNv;
    const v = this.vel;
    const w = this.invMass;
    const tmp = (this.velScratch ??= new Float32Array(v.length));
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
   * One Gauss-Seidel pass over a family. Along a row, constraints `offset` apart share a particle,
   * so each waits for the one before; the pass takes the row's constraints in `offset`
   * interleaved sweeps where that chain would be tight (offset 1: the even ones, then the odd ones),
   * which lets the processor overlap them (about twice as fast, same convergence).
   */
  private solveFamily(f: Family, alphaTilde: number): void {
    const x = this.x;
    const w = this.invMass;
    const R = f.rest;
    const nu = this.simNu;
    const off = f.offset;
    const off3 = 3 * off;
    const { i0, i1, j0, j1 } = f;
    const width = i1 - i0;
    const sweeps = off < 4 ? off + 1 : 1;
    for (let j = j0; j < j1; j++) {
      const row = j * nu;
      const base = (j - j0) * width - i0;
      for (let start = 0; start < sweeps; start++) {
        for (let i = i0 + start; i < i1; i += sweeps) {
          const ia = row + i;
          const wa = w[ia];
          const wb = w[ia + off];
          const a3 = 3 * ia;
          const b3 = a3 + off3;
          const dx = x[b3] - x[a3];
          const dy = x[b3 + 1] - x[a3 + 1];
          const dz = x[b3 + 2] - x[a3 + 2];
          const len = Math.sqrt(dx * dx + dy * dy + dz * dz);
          const den = (wa + wb + alphaTilde) * len;
          if (den < 1e-12) continue;
          // Delta lambda = -C / (wa + wb + alpha~), lambda starting at 0 each substep.
          const s = (len - R[base + i]) / den;
          const sa = wa * s;
          const sb = wb * s;
          x[a3] += sa * dx;
          x[a3 + 1] += sa * dy;
          x[a3 + 2] += sa * dz;
          x[b3] -= sb * dx;
          x[b3 + 1] -= sb * dy;
          x[b3 + 2] -= sb * dz;
        }
      }
    }
  }

  /** Push the point t out of the box grown by `clear` and to `clear` above the floor, in place (the grab's target). */
  private pushOut(t: number[], clear: number): void {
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

  /** Box and floor contacts with friction, for every particle, after a substep's constraints. */
  private collide(): void {
    const x = this.x;
    const p = this.prev;
    const w = this.invMass;
    const count = this.simCount;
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
          // Inside the box: out through the nearest face (the top on a tie).
          let best = by1 - py;
          nx = 0;
          ny = 1;
          nz = 0;
          if (px - bx0 < best) (best = px - bx0), (nx = -1), (ny = 0), (nz = 0);
          if (bx1 - px < best) (best = bx1 - px), (nx = 1), (ny = 0), (nz = 0);
          if (pz - bz0 < best) (best = pz - bz0), (nx = 0), (ny = 0), (nz = -1);
          if (bz1 - pz < best) (best = bz1 - pz), (nx = 0), (ny = 0), (nz = 1);
          if (py - by0 < best) (best = py - by0), (nx = 0), (ny = -1), (nz = 0);
          depth = best + r;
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

  /**
   * The breeze: a wind whose heading swings slowly about the vertical and whose strength travels
   * across the cloth as a wave; each particle is pushed along its normal by the wind's normal
   * component (relative to the particle's own velocity), so the leeward sides lift and ripple, the
   * windward ones press on the box, and the top (square to a level wind) is left alone.
   */
  private windAccelerations(): Float32Array {
    const count = this.simCount;
    const acc = (this.windAcc ??= new Float32Array(3 * count));
    const n = gridNormals(this.x, this.simNu, this.simNv, this.simNormals);
    const x = this.x;
    const v = this.vel;
    const t = this.windTime;
    const heading = 0.6 + 1.3 * Math.sin(0.13 * t);
    const dx = Math.cos(heading);
    const dz = Math.sin(heading);
    const dy = 0.15;
    const W = this.windStrength;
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

  /** The mesh from the lattice (simStride > 1): interpolation, the rest detail in the local frame, the push out. */
  private syncMesh(): void {
    this.meshStale = false;
    const up = this.up;
    if (!up) return; // the mesh is the lattice, kept out of the box by the contacts
    const x = this.x;
    const fr = up.frames;
    latticeFrames(x, this.simNu, this.simNv, fr);
    const out = this.mesh;
    const d = up.detail;
    const cell = up.cell;
    const fu = up.fu;
    const fv = up.fv;
    const row = up.row;
    const F = new Float32Array(9);
    const q = [0, 0, 0];
    const g = [0, 0, 0];
    // Where a vertex may need keeping out (the rounded box's bounds, the floor).
    const box = this.box;
    const R = Math.max(this.meshClearance, this.meshEdgeRadius);
    const bx0 = box ? box.min[0] - R : Infinity;
    const by0 = box ? this.boxBottom - R : Infinity;
    const bz0 = box ? box.min[2] - R : Infinity;
    const bx1 = box ? box.max[0] + R : -Infinity;
    const by1 = box ? box.max[1] + R : -Infinity;
    const bz1 = box ? box.max[2] + R : -Infinity;
    const floor = this.floorY + MESH_FLOOR_CLEARANCE;
    for (let k = 0; k < this.count; k++) {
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
      const p00 = 3 * c00;
      const p10 = p00 + 3;
      const p01 = p00 + 3 * row;
      const p11 = p01 + 3;
      const f00 = 9 * c00;
      const f10 = f00 + 9;
      const f01 = f00 + 9 * row;
      const f11 = f01 + 9;
      let px = 0;
      let py = 0;
      let pz = 0;
      px += w00 * (x[p00] + a * fr[f00] + b * fr[f00 + 3] + c * fr[f00 + 6]);
      py += w00 * (x[p00 + 1] + a * fr[f00 + 1] + b * fr[f00 + 4] + c * fr[f00 + 7]);
      pz += w00 * (x[p00 + 2] + a * fr[f00 + 2] + b * fr[f00 + 5] + c * fr[f00 + 8]);
      px += w10 * (x[p10] + a * fr[f10] + b * fr[f10 + 3] + c * fr[f10 + 6]);
      py += w10 * (x[p10 + 1] + a * fr[f10 + 1] + b * fr[f10 + 4] + c * fr[f10 + 7]);
      pz += w10 * (x[p10 + 2] + a * fr[f10 + 2] + b * fr[f10 + 5] + c * fr[f10 + 8]);
      px += w01 * (x[p01] + a * fr[f01] + b * fr[f01 + 3] + c * fr[f01 + 6]);
      py += w01 * (x[p01 + 1] + a * fr[f01 + 1] + b * fr[f01 + 4] + c * fr[f01 + 7]);
      pz += w01 * (x[p01 + 2] + a * fr[f01 + 2] + b * fr[f01 + 5] + c * fr[f01 + 8]);
      px += w11 * (x[p11] + a * fr[f11] + b * fr[f11 + 3] + c * fr[f11 + 6]);
      py += w11 * (x[p11 + 1] + a * fr[f11 + 1] + b * fr[f11 + 4] + c * fr[f11 + 7]);
      pz += w11 * (x[p11 + 2] + a * fr[f11 + 2] + b * fr[f11 + 5] + c * fr[f11 + 8]);
      if (py < floor || (px > bx0 && px < bx1 && py > by0 && py < by1 && pz > bz0 && pz < bz1)) {
        // Near the box or under the floor: the interpolated normal, and keep the vertex out.
        for (let m = 6; m < 9; m++) F[m] = w00 * fr[f00 + m] + w10 * fr[f10 + m] + w01 * fr[f01 + m] + w11 * fr[f11 + m];
        q[0] = px;
        q[1] = py;
        q[2] = pz;
        this.keepOut(q, F, g);
        px = q[0];
        py = q[1];
        pz = q[2];
      }
      out[3 * k] = px;
      out[3 * k + 1] = py;
      out[3 * k + 2] = pz;
    }
    this.clearMeshEdges();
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
    // Inside the inner box: the nearest face (the top on a tie).
    let best = y1 - py;
    g[0] = 0;
    g[1] = 1;
    g[2] = 0;
    if (px - x0 < best) (best = px - x0), (g[0] = -1), (g[1] = 0), (g[2] = 0);
    if (x1 - px < best) (best = x1 - px), (g[0] = 1), (g[1] = 0), (g[2] = 0);
    if (pz - z0 < best) (best = pz - z0), (g[0] = 0), (g[1] = 0), (g[2] = -1);
    if (z1 - pz < best) (best = z1 - pz), (g[0] = 0), (g[1] = 0), (g[2] = 1);
    if (py - y0 < best) (best = py - y0), (g[0] = 0), (g[1] = -1), (g[2] = 0);
    return -best - R;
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

  /**
   * Keep a mesh vertex q out of the rounded box and above the floor. Inside, it moves along the
   * cloth's normal (F[6..8], turned to face out of the box) rather than to the nearest point
   * outside: the vertices of a patch pulled over an edge or a corner then all move the same way,
   * and the patch lifts off whole instead of splitting round the edge.
   */
  private keepOut(q: number[], F: Float32Array, g: number[]): void {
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
   * The mesh's edges (the grid's and each quad's diagonal, as the drape triangulates it) that still
   * pass within MESH_EDGE_CLEARANCE of the box, near its edges and corners, where the lattice is pulled tight over the box
   * and the mesh's vertices lie on either side of an edge: each is pushed out at its deepest point
   * (the signed distance is convex along a segment), its two ends sharing the push. Two passes.
   */
  private clearMeshEdges(): void {
    const box = this.box;
    if (!box) return;
    const { nu, nv } = this;
    const x = this.mesh;
    const margin = 0.025;
    const cx = 0.5 * (box.min[0] + box.max[0]);
    const cy = 0.5 * (box.min[1] + box.max[1]);
    const cz = 0.5 * (box.min[2] + box.max[2]);
    const hx = 0.5 * (box.max[0] - box.min[0]);
    const hy = 0.5 * (box.max[1] - box.min[1]);
    const hz = 0.5 * (box.max[2] - box.min[2]);
    const near = this.nearEdge ??= new Int32Array(this.count);
    let m = 0;
    for (let k = 0; k < this.count; k++) {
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
    this.sdfCache ??= { d: new Float32Array(this.count), g: new Float32Array(3 * this.count), stamp: new Int32Array(this.count), now: 0 };
    for (let pass = 0; pass < 2; pass++) {
      this.sdfCache.now++;
      for (let q = 0; q < m; q++) {
        const k = near[q];
        const i = k % nu;
        const j = (k - i) / nu;
        if (i + 1 < nu) this.clearSegment(k, k + 1, g);
        if (j + 1 < nv) this.clearSegment(k, k + nu, g);
        if (i + 1 < nu && j + 1 < nv) {
          // The drape's diagonal: a-d, or b-c where the quadrant flips it (drape.ts).
          if (i < halfU !== j < halfV) this.clearSegment(k + 1, k + nu, g);
          else this.clearSegment(k, k + nu + 1, g);
        }
      }
    }
  }

  private clearSegment(a: number, b: number, g: number[]): void {
    const x = this.mesh;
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
    const exactA = this.vertexSdf(a);
    const exactB = this.vertexSdf(b);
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
    this.sdfCache!.stamp[a] = this.sdfCache!.stamp[b] = 0;
  }

  /**
   * Mesh vertex k's distance to the box grown by MESH_EDGE_CLEARANCE and its gradient, into the
   * cache (once a pass); false where the vertex is far enough out that only a lower bound is known.
   */
  private vertexSdf(k: number): boolean {
    const cache = this.sdfCache!;
    if (cache.stamp[k] !== cache.now) {
      const x = this.mesh;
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
}

// ---------------------------------------------------------------------------
// Grid helpers

/** Vertex normals of a row-major grid of nu x nv points (u x v: the drape's front), into out. */
export function gridNormals(x: Float32Array, nu: number, nv: number, out: Float32Array): Float32Array {
  for (let j = 0; j < nv; j++) {
    const j0 = j > 0 ? j - 1 : j;
    const j1 = j < nv - 1 ? j + 1 : j;
    for (let i = 0; i < nu; i++) {
      const i0 = i > 0 ? i - 1 : i;
      const i1 = i < nu - 1 ? i + 1 : i;
      const a = 3 * (j * nu + i0);
      const b = 3 * (j * nu + i1);
      const c = 3 * (j0 * nu + i);
      const d = 3 * (j1 * nu + i);
      const ux = x[b] - x[a];
      const uy = x[b + 1] - x[a + 1];
      const uz = x[b + 2] - x[a + 2];
      const vx = x[d] - x[c];
      const vy = x[d + 1] - x[c + 1];
      const vz = x[d + 2] - x[c + 2];
      let nx = uy * vz - uz * vy;
      let ny = uz * vx - ux * vz;
      let nz = ux * vy - uy * vx;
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

/** Orthonormal frames (u tangent, v tangent, normal) of a lattice's vertices, 9 floats each. */
function latticeFrames(x: Float32Array, nu: number, nv: number, out: Float32Array): void {
  for (let j = 0; j < nv; j++) {
    const j0 = j > 0 ? j - 1 : j;
    const j1 = j < nv - 1 ? j + 1 : j;
    for (let i = 0; i < nu; i++) {
      const i0 = i > 0 ? i - 1 : i;
      const i1 = i < nu - 1 ? i + 1 : i;
      const a = 3 * (j * nu + i0);
      const b = 3 * (j * nu + i1);
      const c = 3 * (j0 * nu + i);
      const d = 3 * (j1 * nu + i);
      let ux = x[b] - x[a];
      let uy = x[b + 1] - x[a + 1];
      let uz = x[b + 2] - x[a + 2];
      const vx = x[d] - x[c];
      const vy = x[d + 1] - x[c + 1];
      const vz = x[d + 2] - x[c + 2];
      let nx = uy * vz - uz * vy;
      let ny = uz * vx - ux * vz;
      let nz = ux * vy - uy * vx;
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

/** Mesh vertex k's interpolated lattice position (P) and frame (F: 3 vectors), from lattice positions x. */
function interpolate(up: Upsampling, x: Float32Array, k: number, P: number[], F: Float32Array): void {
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
  for (let q = 0; q < 3; q++) P[q] = w00 * x[3 * c00 + q] + w10 * x[3 * c10 + q] + w01 * x[3 * c01 + q] + w11 * x[3 * c11 + q];
  const f = up.frames;
  for (let q = 0; q < 9; q++) F[q] = w00 * f[9 * c00 + q] + w10 * f[9 * c10 + q] + w01 * f[9 * c01 + q] + w11 * f[9 * c11 + q];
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
