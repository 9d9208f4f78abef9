// The drape's cloth simulation (src/studio/cloth/) in Node: the solver left alone stays in the
// drape's shape; a hem grabbed and lifted pulls its neighbours up and, let go, falls back and
// sleeps; the breeze waves the cloth without blowing it off the box; and the controller's
// main-thread fallback (Node has no Worker) drives a drape mesh's attributes.
import { beforeAll, describe, expect, it } from 'vitest';
import * as THREE from 'three';
import { createDrapeGeometry, drapeLayout, DRAPE_DEFAULT_SEGMENTS_U, DRAPE_DEFAULT_SEGMENTS_V } from '../../src/three/scenes/index.ts';
import { ClothSolver, drapeSolverOptions } from '../../src/studio/cloth/clothSolver.ts';
import { ClothController } from '../../src/studio/cloth/ClothController.ts';
import { FRAME_STRIDE, writeFrame } from '../../src/studio/cloth/clothFrame.ts';

const DT = 1 / 60;
const NU = DRAPE_DEFAULT_SEGMENTS_U + 1;
const NV = DRAPE_DEFAULT_SEGMENTS_V + 1;
const HALF_BOX = drapeLayout.boxWidth / 2;

let rest: Float32Array;
const newSolver = (extra: object = {}) => new ClothSolver({ ...drapeSolverOptions(rest, DRAPE_DEFAULT_SEGMENTS_U, DRAPE_DEFAULT_SEGMENTS_V, drapeLayout), ...extra });

/** Steps the solver for `seconds`; the mean time of the steps that ran (not asleep), ms. */
function run(s: ClothSolver, seconds: number, each?: (k: number) => void): number {
  const steps = Math.round(seconds / DT);
  let ms = 0;
  let ran = 0;
  for (let k = 0; k < steps; k++) {
    each?.(k);
    const t0 = performance.now();
    if (s.step(DT)) {
      ms += performance.now() - t0;
      ran++;
    }
  }
  return ran ? ms / ran : 0;
}

/** Displacement of every vertex from the drape: max and mean, metres. */
function displacement(x: Float32Array): { max: number; mean: number } {
  let max = 0;
  let sum = 0;
  for (let k = 0; k < x.length; k += 3) {
    const d = Math.hypot(x[k] - rest[k], x[k + 1] - rest[k + 1], x[k + 2] - rest[k + 2]);
    sum += d;
    if (d > max) max = d;
  }
  return { max, mean: sum / (x.length / 3) };
}

/** What is wrong with a shape: NaNs, vertices under the floor, vertices inside the box. */
function faults(x: Float32Array): { nan: number; underFloor: number; inBox: number } {
  let nan = 0;
  let underFloor = 0;
  let inBox = 0;
  for (let k = 0; k < x.length; k += 3) {
    const [px, py, pz] = [x[k], x[k + 1], x[k + 2]];
    if (!Number.isFinite(px) || !Number.isFinite(py) || !Number.isFinite(pz)) nan++;
    if (py < 0) underFloor++;
    if (Math.abs(px) < HALF_BOX && Math.abs(pz) < HALF_BOX && py < drapeLayout.boxHeight && py > 0) inBox++;
  }
  return { nan, underFloor, inBox };
}

const at = (x: Float32Array, k: number) => new THREE.Vector3(x[3 * k], x[3 * k + 1], x[3 * k + 2]);

beforeAll(() => {
  rest = createDrapeGeometry().getAttribute('position').array as Float32Array;
});

describe('ClothSolver', () => {
  it('lays its particles on every other vertex and counts its constraints', () => {
    const s = newSolver();
    expect([s.nu, s.nv, s.count]).toEqual([NU, NV, NU * NV]);
    expect([s.simNu, s.simNv]).toEqual([76, 64]);
    const c = s.constraintCounts;
    expect(c.structural).toBe(75 * 64 + 76 * 63);
    expect(c.shear).toBe(2 * 75 * 63);
    expect(c.bending).toBe(74 * 64 + 76 * 62 + 70 * 64 + 76 * 58);
    // At rest the mesh is the drape it was given, exactly.
    expect(s.positions).toEqual(rest);
  });

  it('stays in the drape shape from rest, inside nothing, and logs its step time', () => {
    const s = newSolver();
    const ms = run(s, 2);
    const x = s.positions;
    expect(faults(x)).toEqual({ nan: 0, underFloor: 0, inBox: 0 });
    const d = displacement(x);
    expect(d.max).toBeLessThan(0.03);
    expect(d.mean).toBeLessThan(0.01);
    // What the worker adds for each frame it sends: the mesh from the lattice, its normals and tangents.
    const f = newSolver();
    const frame = new Float32Array(FRAME_STRIDE * f.count + 6);
    let frameMs = 0;
    for (let k = 0; k < 30; k++) {
      f.step(DT);
      const t0 = performance.now();
      writeFrame(f, frame);
      if (k >= 10) frameMs += (performance.now() - t0) / 20; // after the compiler has warmed up
    }
    console.log(
      `cloth: mean solver step ${ms.toFixed(2)} ms (1/60 s, ${s.simNu} x ${s.simNv} particles), and ${frameMs.toFixed(2)} ms a frame for the ${NU} x ${NV} mesh, ` +
        `its normals and tangents; from rest it settled ${(100 * d.mean).toFixed(2)} cm on average, ${(100 * d.max).toFixed(2)} cm at most`,
    );
  });

  it('lifts a grabbed hem and its neighbours, and lets it fall back and sleep', () => {
    const s = newSolver();
    run(s, 1);
    const hem = Math.floor(NU / 2); // the middle of the front hem (v = 0)
    const start = at(s.positions, hem);
    const neighbours = [hem - 1, hem + 1, hem + NU, hem + 2 * NU];
    const before = neighbours.map((k) => at(s.positions, k));
    const far = at(s.positions, (NV - 1) * NU + hem); // the back hem
    s.grab(hem, start.toArray());
    expect(s.asleep).toBe(false);
    run(s, 0.5, (k) => s.moveGrab([start.x, start.y + (0.3 * (k + 1)) / 30, start.z]));
    const lifted = at(s.positions, hem);
    expect(lifted.y - start.y).toBeGreaterThan(0.25);
    for (const [n, k] of neighbours.entries()) expect(at(s.positions, k).y - before[n].y).toBeGreaterThan(0.15);
    expect(at(s.positions, (NV - 1) * NU + hem).distanceTo(far)).toBeLessThan(0.05);
    expect(faults(s.positions)).toEqual({ nan: 0, underFloor: 0, inBox: 0 });

    s.release();
    let slept = -1;
    run(s, 3, (k) => {
      if (slept < 0 && s.asleep) slept = k * DT;
    });
    if (slept < 0 && s.asleep) slept = 3;
    expect(s.asleep).toBe(true);
    expect(slept).toBeGreaterThan(0);
    const d = displacement(s.positions);
    expect(d.mean).toBeLessThan(0.02);
    expect(faults(s.positions)).toEqual({ nan: 0, underFloor: 0, inBox: 0 });
    // Asleep, a step does nothing.
    const frozen = s.positions.slice();
    expect(s.step(DT)).toBe(false);
    expect(s.positions).toEqual(frozen);
  });

  it('waves in the breeze and stays on the box', () => {
    const s = newSolver();
    s.setWind(true);
    const top = Math.floor(NV / 2) * NU + Math.floor(NU / 2);
    let moved = 0;
    run(s, 2, () => {
      moved = Math.max(moved, displacement(s.positions).max);
    });
    expect(moved).toBeGreaterThan(0.08);
    expect(s.asleep).toBe(false);
    const x = s.positions;
    expect(faults(x)).toEqual({ nan: 0, underFloor: 0, inBox: 0 });
    // The top stays put: the middle of the cloth has not slid.
    expect(at(x, top).distanceTo(at(rest, top))).toBeLessThan(0.01);
    s.setWind(false);
    run(s, 4);
    expect(s.asleep).toBe(true);
  });

  it('resets to the drape exactly, asleep, and survives being flung about', () => {
    const s = newSolver();
    let seed = 7;
    const rnd = () => (seed = (seed * 16807) % 2147483647) / 2147483647;
    s.grab(0, [0, 1, 0]);
    run(s, 1, (k) => {
      if (k % 10 === 0) s.moveGrab([(rnd() - 0.5) * 3, rnd() * 1.5, (rnd() - 0.5) * 3]);
    });
    expect(faults(s.positions)).toEqual({ nan: 0, underFloor: 0, inBox: 0 });
    expect(s.maxSpeed).toBeLessThanOrEqual(12);
    s.moveGrab([NaN, 0, 0]); // ignored
    s.reset();
    expect(s.asleep).toBe(true);
    expect(s.grabbedVertex).toBe(-1);
    expect(s.positions).toEqual(rest);
  });

  it('runs with a particle on every vertex (simStride 1), and refuses bad input', () => {
    const geometry = createDrapeGeometry({ segmentsU: 40, segmentsV: 34 });
    const small = geometry.getAttribute('position').array as Float32Array;
    const s = new ClothSolver({ ...drapeSolverOptions(small, 40, 34, drapeLayout), simStride: 1 });
    expect([s.simNu, s.simNv]).toEqual([41, 35]);
    for (let k = 0; k < 60; k++) s.step(DT);
    expect(faults(s.positions).nan).toBe(0);
    expect(() => new ClothSolver({ ...drapeSolverOptions(small, 40, 33, drapeLayout) })).toThrow(RangeError);
    expect(() => s.grab(-1, [0, 0, 0])).toThrow(RangeError);
  });

  it('writes frames with unit normals facing out and tangents along +u', () => {
    const s = newSolver();
    const frame = new Float32Array(FRAME_STRIDE * s.count + 6);
    writeFrame(s, frame);
    const n = s.count;
    const top = Math.floor(NV / 2) * NU + Math.floor(NU / 2);
    expect(frame.subarray(0, 3 * n)).toEqual(rest);
    expect(frame[3 * n + 3 * top + 1]).toBeCloseTo(1, 5); // the top's normal: up
    expect(frame[6 * n + 4 * top]).toBeCloseTo(1, 5); // its tangent: +x (u)
    expect(frame[6 * n + 4 * top + 3]).toBe(1);
    // Three's own tangents of the drape agree on the handedness everywhere.
    const tangents = createDrapeGeometry().getAttribute('tangent').array as Float32Array;
    let agree = 0;
    for (let k = 0; k < n; k++) if (Math.sign(tangents[4 * k + 3]) === frame[6 * n + 4 * k + 3]) agree++;
    expect(agree / n).toBeGreaterThan(0.99);
    const b = FRAME_STRIDE * n;
    expect(frame[b + 1]).toBeGreaterThanOrEqual(0.002 - 1e-6); // the lowest point
    expect(frame[b + 4]).toBeCloseTo(drapeLayout.boxHeight + drapeLayout.clearance, 4);
  });
});

describe('ClothController (main-thread fallback, as in Node)', () => {
  const pump = async (c: ClothController, ms: number) => {
    const end = performance.now() + ms;
    while (performance.now() < end) {
      c.update();
      await new Promise((r) => setTimeout(r, 4));
    }
  };

  it('drives the drape mesh: grab, drag, release, reset, dispose', async () => {
    const geometry = createDrapeGeometry();
    const mesh = new THREE.Mesh(geometry, new THREE.MeshStandardMaterial());
    const c = new ClothController(mesh, { budgetMs: 1000 });
    expect(c.threaded).toBe(false);
    expect(c.moving).toBe(false);
    const position = geometry.getAttribute('position') as THREE.BufferAttribute;
    const tangent = geometry.getAttribute('tangent') as THREE.BufferAttribute;
    const hem = Math.floor(NU / 2) + 2 * NU;
    const start = new THREE.Vector3().fromBufferAttribute(position, hem);
    const version = position.version;
    c.grab(hem, start);
    expect(c.moving).toBe(true);
    c.drag(start.clone().add(new THREE.Vector3(0, 0.3, 0)));
    await pump(c, 800);
    expect(c.frames).toBeGreaterThan(3);
    expect(position.version).toBeGreaterThan(version);
    expect(tangent.version).toBeGreaterThan(0);
    expect(new THREE.Vector3().fromBufferAttribute(position, hem).y - start.y).toBeGreaterThan(0.1);
    expect(geometry.boundingSphere!.containsPoint(new THREE.Vector3().fromBufferAttribute(position, hem))).toBe(true);
    c.release();
    expect(c.moving).toBe(true);
    c.animate(true);
    expect(c.animating).toBe(true);
    c.animate(false);
    c.reset();
    expect(c.moving).toBe(false);
    expect(position.array).toEqual(createDrapeGeometry().getAttribute('position').array);
    c.dispose();
    expect(c.moving).toBe(false);
    c.grab(hem, start); // ignored once disposed
    c.update();
  });

  it('refuses a mesh that is not a uv grid', () => {
    const mesh = new THREE.Mesh(new THREE.SphereGeometry(1, 8, 6).toNonIndexed(), new THREE.MeshBasicMaterial());
    expect(() => new ClothController(mesh)).toThrow(/grid/);
  });
});
