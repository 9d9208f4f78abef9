/**
 * Types of the render page's numerics-at-the-edges API (`window.weftEdges`, src/cli/page/edges.ts),
 * shared by the page (browser) and the tests that call it (Node): many GPU probes in one call,
 * and small renders of the material on meshes built from plain arrays (tangents that are zero,
 * parallel to the normal or not finite; uv triangles of zero area), each reporting how many of
 * its pixels are not finite. Type-only on the Node side.
 */
import type { AaMode } from '../../model/modes.ts';
import type { ProbeCaseJson } from './api.ts';

/** A probe case with an optional pixel footprint (src/three/probe.ts's ProbeCase). */
export interface EdgeProbeCase extends ProbeCaseJson {
  dUVdx?: [number, number];
  dUVdy?: [number, number];
}

/** One probe: the GLSL `body` of probe() over `cases` with the fabric `fabric` (checked by the schema). */
export interface EdgeProbeJob {
  fabric: unknown;
  cases: EdgeProbeCase[];
  body: string;
}

/**
 * A mesh as plain arrays: three floats a vertex for position and normal, two for uv, four for
 * tangent (optional: without it the material gives the geometry its own), three indices a triangle.
 * Values may be NaN or infinite (page.evaluate carries them).
 */
export interface EdgeMeshJson {
  position: number[];
  normal: number[];
  uv: number[];
  tangent?: number[];
  index: number[];
}

/** One render of the material: a mesh seen from `eye` looking at the origin, lit by one directional light and a hemisphere light. */
export interface EdgeFrameJob {
  fabric: unknown;
  aaMode: AaMode;
  mesh: EdgeMeshJson;
  /** The camera's position (it looks at the origin, +y up). */
  eye: [number, number, number];
  /** Direction towards the directional light. */
  light: [number, number, number];
  /** Both sides of the mesh drawn (default true). */
  doubleSided?: boolean;
  /** Square render, pixels a side. */
  size: number;
}

export interface EdgeFrameResult {
  /** Pixels with a NaN or infinite channel. */
  nonFinite: number;
  /** Pixels the mesh covers (alpha above zero; the target is cleared to transparent black). */
  covered: number;
  /** Covered pixels whose colour is not black. */
  lit: number;
  /** Smallest colour channel over the covered pixels (finite ones). */
  minChannel: number;
}

/** `window.weftEdges`. */
export interface WeftEdgesApi {
  /** Each job's probe results, three floats a case. */
  probeBatch(jobs: EdgeProbeJob[]): number[][];
  /** Each job rendered into an RGBA32F target, its pixels counted. */
  renderFrames(jobs: EdgeFrameJob[]): EdgeFrameResult[];
}

declare global {
  interface Window {
    weftEdges?: WeftEdgesApi;
  }
}
