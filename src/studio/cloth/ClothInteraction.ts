// Grabbing the simulated drape with the pointer. A press on the cloth (three's Raycaster against
// the mesh) grabs the vertex of the hit triangle nearest the hit point and turns the orbit off
// for the length of the drag; moving the pointer drags that vertex across the plane through the
// hit point that faces the camera; letting go (or a cancelled pointer) releases the cloth, which
// falls back over the box, and turns the orbit back on. A press that misses the cloth leaves the
// orbit alone. The listener for the press runs in the capture phase, ahead of OrbitControls' own
// (registered on the same canvas), so that the orbit never starts under a grab.
import * as THREE from 'three';
import type { ClothController } from './ClothController.ts';

export interface ClothInteractionOptions {
  canvas: HTMLCanvasElement;
  /** The camera the canvas shows (read at each press: the studio may swap it). */
  camera: () => THREE.Camera;
  mesh: THREE.Mesh;
  controller: Pick<ClothController, 'grab' | 'drag' | 'release'>;
  /** The orbit to turn off while dragging (read at each press), or none. */
  controls: () => { enabled: boolean } | null;
  /** Called when a grab starts and when it ends. */
  onGrab?: () => void;
  onRelease?: () => void;
}

export class ClothInteraction {
  /** Whether a drag is under way. */
  get dragging(): boolean {
    return this.pointerId !== null;
  }

  private readonly opts: ClothInteractionOptions;
  private readonly raycaster = new THREE.Raycaster();
  private readonly ndc = new THREE.Vector2();
  private readonly plane = new THREE.Plane();
  private readonly offset = new THREE.Vector3();
  private readonly hit = new THREE.Vector3();
  private pointerId: number | null = null;
  private controlsWere: { target: { enabled: boolean }; enabled: boolean } | null = null;
  private camera: THREE.Camera | null = null;

  constructor(opts: ClothInteractionOptions) {
    this.opts = opts;
    const c = opts.canvas;
    c.addEventListener('pointerdown', this.onDown, { capture: true });
    c.addEventListener('pointermove', this.onMove);
    c.addEventListener('pointerup', this.onUp);
    c.addEventListener('pointercancel', this.onUp);
    c.addEventListener('lostpointercapture', this.onUp);
  }

  /** Removes the listeners; a drag under way is released and the orbit turned back on. */
  dispose(): void {
    const c = this.opts.canvas;
    c.removeEventListener('pointerdown', this.onDown, { capture: true });
    c.removeEventListener('pointermove', this.onMove);
    c.removeEventListener('pointerup', this.onUp);
    c.removeEventListener('pointercancel', this.onUp);
    c.removeEventListener('lostpointercapture', this.onUp);
    this.end();
  }

  private readonly onDown = (e: PointerEvent): void => {
    if (this.pointerId !== null || e.button !== 0 || !e.isPrimary) return;
    const camera = this.opts.camera();
    const mesh = this.opts.mesh;
    this.setRay(e, camera);
    const hits = this.raycaster.intersectObject(mesh, false);
    const hit = hits[0];
    if (!hit || !hit.face) return; // a miss: the orbit takes it
    // The hit triangle's vertex nearest the hit point.
    const position = mesh.geometry.getAttribute('position');
    const local = mesh.worldToLocal(hit.point.clone());
    let vertex = hit.face.a;
    let best = Infinity;
    const v = new THREE.Vector3();
    for (const k of [hit.face.a, hit.face.b, hit.face.c]) {
      const d = v.fromBufferAttribute(position, k).distanceToSquared(local);
      if (d < best) {
        best = d;
        vertex = k;
      }
    }
    // Drag on the plane through the hit point facing the camera; keep the vertex's offset from
    // the pointer so that the cloth does not jump under it.
    const normal = camera.getWorldDirection(new THREE.Vector3());
    this.plane.setFromNormalAndCoplanarPoint(normal, hit.point);
    const vertexWorld = mesh.localToWorld(v.fromBufferAttribute(position, vertex));
    this.offset.copy(vertexWorld).sub(hit.point);
    this.camera = camera;
    this.pointerId = e.pointerId;
    const controls = this.opts.controls();
    if (controls) {
      this.controlsWere = { target: controls, enabled: controls.enabled };
      controls.enabled = false;
    }
    try {
      this.opts.canvas.setPointerCapture(e.pointerId);
    } catch {
      // A synthetic or already-gone pointer: the move and up listeners still see it on the canvas.
    }
    e.preventDefault();
    this.opts.controller.grab(vertex, vertexWorld);
    this.opts.onGrab?.();
  };

  private readonly onMove = (e: PointerEvent): void => {
    if (e.pointerId !== this.pointerId || !this.camera) return;
    this.setRay(e, this.camera);
    if (!this.raycaster.ray.intersectPlane(this.plane, this.hit)) return; // the plane is behind the camera
    this.opts.controller.drag(this.hit.add(this.offset));
  };

  private readonly onUp = (e: PointerEvent): void => {
    if (e.pointerId !== this.pointerId) return;
    this.end();
  };

  private end(): void {
    if (this.pointerId === null) return;
    const id = this.pointerId;
    this.pointerId = null;
    this.camera = null;
    try {
      if (this.opts.canvas.hasPointerCapture(id)) this.opts.canvas.releasePointerCapture(id);
    } catch {
      // gone already
    }
    this.opts.controller.release();
    if (this.controlsWere) {
      this.controlsWere.target.enabled = this.controlsWere.enabled;
      this.controlsWere = null;
    }
    this.opts.onRelease?.();
  }

  private setRay(e: PointerEvent, camera: THREE.Camera): void {
    const rect = this.opts.canvas.getBoundingClientRect();
    this.ndc.set(((e.clientX - rect.left) / rect.width) * 2 - 1, -((e.clientY - rect.top) / rect.height) * 2 + 1);
    this.raycaster.setFromCamera(this.ndc, camera);
  }
}
