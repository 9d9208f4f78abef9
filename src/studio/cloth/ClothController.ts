// The drape's simulated cloth on the main thread's side: ClothController owns the simulation of
// one drape mesh (src/three/scenes/drape.ts) and keeps its geometry up to date. The solver
// (clothSolver.ts) runs in a module Worker (clothWorker.ts) at a fixed 60 steps a second; each
// frame the worker sends back is copied into the geometry's position, normal and tangent
// attributes (WovenFabricMaterial reads the tangent attribute when there is one, and the drape
// has one) by update(), which the render loop calls before drawing: that copy is all the main
// thread does for the cloth (a few tenths of a millisecond). Where no Worker can be made (or it
// fails), the solver steps on this thread in update() instead, on a coarser lattice, never more
// than `budgetMs` a frame on average (the steps and the frame they make): on a slow machine the
// cloth then moves in slow motion rather than stalling the view. The cloth starts asleep in the
// drape's closed-form shape, exactly as the scene built it, and the first grab or the wind wakes
// it; `moving` says when it has stopped again.
import * as THREE from 'three';
import { drapeLayout } from '../../three/scenes/drape.ts';
import { ClothSolver, drapeSolverOptions, type ClothSolverOptions } from './clothSolver.ts';
import { FRAME_STRIDE, writeFrame, type ClothReply, type ClothRequest } from './clothFrame.ts';

export interface ClothControllerOptions {
  /** Run the solver in a Worker (default true; false: on this thread, within budgetMs). */
  worker?: boolean;
  /** Solver settings over the drape's (clothSolver.ts, ClothSolverOptions). */
  solver?: Partial<Omit<ClothSolverOptions, 'positions' | 'segmentsU' | 'segmentsV'>>;
  /** Steps per second (default 60). */
  hz?: number;
  /** Main-thread fallback: the most time the cloth takes of a frame, on average, ms (default 4). */
  budgetMs?: number;
  /** Start simulating at once instead of asleep in the drape's shape (default false). */
  awake?: boolean;
  /** Called when a new frame has arrived (for a renderer that draws on demand). */
  onFrame?: () => void;
}

/** The drape's grid as its uv attribute lays it out: u = i / segmentsU, v = j / segmentsV, row-major. */
function gridOf(geometry: THREE.BufferGeometry): { segmentsU: number; segmentsV: number } {
  const uv = geometry.getAttribute('uv');
  const count = geometry.getAttribute('position')?.count ?? 0;
  if (!uv || uv.count !== count || count < 9) throw new Error('ClothController: the mesh needs a position and a uv per vertex');
  let nu = 1;
  while (nu < count && uv.getY(nu) === uv.getY(0)) nu++;
  const nv = count / nu;
  if (!Number.isInteger(nv) || nu < 3 || nv < 3) throw new Error('ClothController: the mesh is not a regular uv grid');
  const su = nu - 1;
  const sv = nv - 1;
  for (const k of [0, nu - 1, count - nu, count - 1, Math.floor(count / 2)]) {
    const i = k % nu;
    const j = (k - i) / nu;
    if (Math.abs(uv.getX(k) - i / su) > 1e-4 || Math.abs(uv.getY(k) - j / sv) > 1e-4) {
      throw new Error('ClothController: the mesh is not a regular uv grid (u = i / segmentsU, v = j / segmentsV)');
    }
  }
  return { segmentsU: su, segmentsV: sv };
}

export class ClothController {
  readonly mesh: THREE.Mesh;
  /** Whether the solver runs in a Worker (false: on this thread). */
  get threaded(): boolean {
    return this.worker !== null;
  }
  /** Mean solver step time, ms (in the worker, or here in the fallback). */
  stepMs = 0;
  /** Frames applied to the geometry so far. */
  frames = 0;

  private readonly geometry: THREE.BufferGeometry;
  private readonly position: THREE.BufferAttribute;
  private readonly normal: THREE.BufferAttribute | null;
  private readonly tangent: THREE.BufferAttribute | null;
  private readonly rest: { position: Float32Array; normal: Float32Array | null; tangent: Float32Array | null; box: THREE.Box3 | null; sphere: THREE.Sphere | null };
  private readonly count: number;
  private readonly options: ClothSolverOptions;
  private readonly hz: number;
  private readonly budgetMs: number;
  private readonly onFrame: (() => void) | undefined;

  private worker: Worker | null = null;
  private solver: ClothSolver | null = null;
  private pending: Extract<ClothReply, { type: 'frame' }> | null = null;
  private epoch = 0;
  private workerMoving = false;
  private grabbing = false;
  private windOn = false;
  private disposed = false;
  // The fallback's clock.
  private fallbackFrame: Float32Array | null = null;
  private lastUpdate = 0;
  private lag = 0;
  private spent = 0;
  private readonly local = new THREE.Vector3();

  constructor(mesh: THREE.Mesh, options: ClothControllerOptions = {}) {
    this.mesh = mesh;
    this.geometry = mesh.geometry;
    const position = this.geometry.getAttribute('position');
    if (!(position instanceof THREE.BufferAttribute) || !(position.array instanceof Float32Array) || position.itemSize !== 3) {
      throw new Error('ClothController: the mesh needs a Float32 position attribute');
    }
    this.position = position;
    const normal = this.geometry.getAttribute('normal');
    const tangent = this.geometry.getAttribute('tangent');
    this.normal = normal instanceof THREE.BufferAttribute && normal.array instanceof Float32Array ? normal : null;
    this.tangent = tangent instanceof THREE.BufferAttribute && tangent.array instanceof Float32Array && tangent.itemSize === 4 ? tangent : null;
    this.count = position.count;
    const { segmentsU, segmentsV } = gridOf(this.geometry);
    const metresPerUv = Number(this.geometry.userData.metresPerUv ?? mesh.userData.metresPerUv ?? drapeLayout.clothSize);
    const layout = { ...drapeLayout, clothSize: metresPerUv };
    this.options = { ...drapeSolverOptions(position.array.slice(), segmentsU, segmentsV, layout), ...options.solver };
    this.rest = {
      position: position.array.slice(),
      normal: this.normal ? (this.normal.array as Float32Array).slice() : null,
      tangent: this.tangent ? (this.tangent.array as Float32Array).slice() : null,
      box: this.geometry.boundingBox?.clone() ?? null,
      sphere: this.geometry.boundingSphere?.clone() ?? null,
    };
    this.hz = options.hz ?? 60;
    this.budgetMs = options.budgetMs ?? 4;
    this.onFrame = options.onFrame;
    // These attributes change every frame while the cloth moves.
    position.setUsage(THREE.DynamicDrawUsage);
    this.normal?.setUsage(THREE.DynamicDrawUsage);
    this.tangent?.setUsage(THREE.DynamicDrawUsage);
    if (options.worker !== false) this.startWorker(!options.awake);
    if (!this.worker) this.startFallback(!options.awake);
  }

  /** Whether the cloth is moving (being dragged, waving, or still settling, or a frame is yet to be shown). */
  get moving(): boolean {
    if (this.disposed) return false;
    if (this.grabbing || this.windOn || this.pending !== null) return true;
    return this.worker ? this.workerMoving : !!this.solver && !this.solver.asleep;
  }

  /** Grab mesh vertex `vertex` and pull it towards `point` (world space). */
  grab(vertex: number, point: THREE.Vector3Like): void {
    if (this.disposed) return;
    if (!Number.isInteger(vertex) || vertex < 0 || vertex >= this.count) throw new RangeError(`ClothController.grab: no vertex ${vertex}`);
    this.grabbing = true;
    const target = this.toLocal(point);
    this.send({ type: 'grab', vertex, target });
    this.solver?.grab(vertex, target);
    this.workerMoving = true;
  }

  /** Move the grabbed vertex's target to `point` (world space). */
  drag(point: THREE.Vector3Like): void {
    if (this.disposed || !this.grabbing) return;
    const target = this.toLocal(point);
    this.send({ type: 'drag', target });
    this.solver?.moveGrab(target);
  }

  /** Let go of the cloth: it falls back over the box and settles. */
  release(): void {
    if (this.disposed || !this.grabbing) return;
    this.grabbing = false;
    this.send({ type: 'release' });
    this.solver?.release();
  }

  /** The "animate" toggle: a breeze that waves the cloth (on) or none (off: it settles). */
  animate(on: boolean): void {
    if (this.disposed || on === this.windOn) return;
    this.windOn = on;
    this.send({ type: 'wind', on });
    this.solver?.setWind(on);
    if (on) this.workerMoving = true;
  }

  /** Whether the breeze is on. */
  get animating(): boolean {
    return this.windOn;
  }

  /** Back to the drape's closed-form shape, at once, at rest (the breeze stays as it is). */
  reset(): void {
    if (this.disposed) return;
    this.grabbing = false;
    this.epoch++;
    this.send({ type: 'reset', epoch: this.epoch });
    this.solver?.reset();
    this.dropPending();
    this.workerMoving = this.windOn;
    this.position.array.set(this.rest.position);
    this.position.needsUpdate = true;
    if (this.normal && this.rest.normal) {
      this.normal.array.set(this.rest.normal);
      this.normal.needsUpdate = true;
    }
    if (this.tangent && this.rest.tangent) {
      this.tangent.array.set(this.rest.tangent);
      this.tangent.needsUpdate = true;
    }
    this.geometry.boundingBox = this.rest.box?.clone() ?? null;
    this.geometry.boundingSphere = this.rest.sphere?.clone() ?? null;
    if (!this.geometry.boundingSphere) this.geometry.computeBoundingSphere();
  }

  /** Call once a frame, before rendering: applies the latest simulated shape to the geometry. */
  update(): void {
    if (this.disposed) return;
    if (this.worker) {
      const frame = this.pending;
      if (!frame) return;
      this.pending = null;
      this.apply(new Float32Array(frame.buffer));
      this.workerMoving = frame.moving;
      this.stepMs = frame.stepMs;
      this.send({ type: 'buffer', buffer: frame.buffer }, [frame.buffer]);
      return;
    }
    this.stepFallback();
  }

  /** Stop the simulation (terminates the worker). The geometry keeps its last shape. */
  dispose(): void {
    if (this.disposed) return;
    this.disposed = true;
    this.worker?.terminate();
    this.worker = null;
    this.solver = null;
    this.pending = null;
  }

  // -------------------------------------------------------------------------

  private toLocal(point: THREE.Vector3Like): [number, number, number] {
    const p = this.local.set(point.x, point.y, point.z);
    this.mesh.updateWorldMatrix(true, false);
    this.mesh.worldToLocal(p);
    return [p.x, p.y, p.z];
  }

  private send(msg: ClothRequest, transfer: Transferable[] = []): void {
    this.worker?.postMessage(msg, transfer);
  }

  private startWorker(asleep: boolean): void {
    if (typeof Worker === 'undefined') return;
    let worker: Worker;
    try {
      worker = new Worker(new URL('./clothWorker.ts', import.meta.url), { type: 'module' });
    } catch (e) {
      console.warn(`ClothController: no worker (${e instanceof Error ? e.message : String(e)}); simulating on the main thread`);
      return;
    }
    worker.onmessage = (e: MessageEvent<ClothReply>) => this.received(e.data);
    worker.onerror = (e) => {
      e.preventDefault();
      this.workerFailed(e.message || 'the worker failed to load');
    };
    this.worker = worker;
    this.send({ type: 'init', options: this.options, hz: this.hz, asleep });
    this.workerMoving = !asleep;
  }

  private received(msg: ClothReply): void {
    if (this.disposed || !this.worker) return;
    if (msg.type === 'error') {
      this.workerFailed(msg.message);
      return;
    }
    if (msg.epoch !== this.epoch) {
      this.send({ type: 'buffer', buffer: msg.buffer }, [msg.buffer]); // from before a reset
      return;
    }
    // Keep only the newest frame; hand the one it supersedes straight back.
    this.dropPending();
    this.pending = msg;
    this.onFrame?.();
  }

  private dropPending(): void {
    const old = this.pending;
    this.pending = null;
    if (old) this.send({ type: 'buffer', buffer: old.buffer }, [old.buffer]);
  }

  /**
   * The worker broke: say so once and go on here, from the drape's shape (the solver's rest
   * lengths come from the shape it starts in, so it cannot take over a dragged one).
   */
  private workerFailed(message: string): void {
    console.warn(`ClothController: the cloth worker failed (${message}); simulating on the main thread`);
    this.worker?.terminate();
    this.worker = null;
    this.pending = null;
    this.grabbing = false;
    this.startFallback(true);
    this.reset();
  }

  private startFallback(asleep: boolean): void {
    // On this thread, a coarser lattice (every third vertex) and fewer substeps: about a third of
    // the worker's cost, for much the same drape (clothSolver.ts).
    const options = { simStride: 3, substeps: 8, ...this.options };
    const solver = new ClothSolver(options);
    if (asleep) solver.reset();
    if (this.windOn) solver.setWind(true);
    this.solver = solver;
    this.fallbackFrame = new Float32Array(FRAME_STRIDE * this.count + 6);
    this.lastUpdate = 0;
  }

  /**
   * The fallback: fixed steps of 1 / hz, and the frame they make, at most budgetMs a frame on
   * average; past that the cloth moves in slow motion, frames without a step between.
   */
  private stepFallback(): void {
    const solver = this.solver;
    if (!solver || solver.asleep) return;
    const now = performance.now();
    const dt = 1 / this.hz;
    if (this.lastUpdate === 0) this.lastUpdate = now - 1000 * dt;
    this.lag = Math.min(this.lag + (now - this.lastUpdate) / 1000, 2 * dt);
    this.lastUpdate = now;
    // `spent`: the time spent beyond the budgets of the frames since.
    this.spent = Math.max(0, this.spent - this.budgetMs);
    if (this.spent > 0) {
      this.lag = 0; // over budget: let time go rather than the frame rate
      return;
    }
    let stepped = false;
    while (this.lag >= dt && !solver.asleep) {
      this.lag -= dt;
      const t0 = performance.now();
      stepped = solver.step(dt) || stepped;
      const ms = performance.now() - t0;
      this.stepMs = this.stepMs ? 0.9 * this.stepMs + 0.1 * ms : ms;
      if (performance.now() - now > this.budgetMs) break;
    }
    if (stepped) {
      const frame = this.fallbackFrame!;
      writeFrame(solver, frame);
      this.apply(frame);
      this.onFrame?.();
    }
    this.spent += performance.now() - now;
  }

  private apply(frame: Float32Array): void {
    const n = this.count;
    this.position.array.set(frame.subarray(0, 3 * n));
    this.position.needsUpdate = true;
    if (this.normal) {
      this.normal.array.set(frame.subarray(3 * n, 6 * n));
      this.normal.needsUpdate = true;
    }
    if (this.tangent) {
      this.tangent.array.set(frame.subarray(6 * n, 10 * n));
      this.tangent.needsUpdate = true;
    }
    const b = FRAME_STRIDE * n;
    const box = (this.geometry.boundingBox ??= new THREE.Box3());
    box.min.set(frame[b], frame[b + 1], frame[b + 2]);
    box.max.set(frame[b + 3], frame[b + 4], frame[b + 5]);
    const sphere = (this.geometry.boundingSphere ??= new THREE.Sphere());
    box.getBoundingSphere(sphere);
    this.frames++;
  }
}
