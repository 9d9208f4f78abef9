// The studio's controller: the designer's document (src/studio/document.ts) and what shows it.
// Every change goes through `change`, which builds the next document, shows it (the material's
// fabric, the scene, the light, the wash, the cloth), records it for undo and keeps it (local
// storage and the page's URL, a moment later); when the next document cannot be shown (a value out
// of range, a garment that will not build), the previous one stays, on screen and in the record,
// and the problem shows in the status line until the next change that works. Undo and redo show
// a recorded document again, the camera excepted (an undo does not jump the view).
import type * as THREE from 'three';
import { scaleWash, washFromPixels, type WashPixels } from '../model/washImage.ts';
import type { WashMap } from '../model/index.ts';
import { metresPerUv } from '../three/scenes/index.ts';
import { sceneWashLayout, washSizeFor, type WashLayout } from '../three/garmentScene.ts';
import { createWashTexture } from '../three/washTexture.ts';
import { generateWash } from '../three/scenes/jeans/index.ts';
import type { WovenFabricMaterial } from '../three/WovenFabricMaterial.ts';
import { fabricOf, type StudioDocument } from './document.ts';
import { History } from './history.ts';
import { documentToHash, saveGarmentFiles, saveToStorage } from './persist.ts';
import type { LoadedGarment, NamedBytes } from './files.ts';
import type { LightingChoice } from './lighting.ts';
import type { Viewport } from './viewport.ts';

/** Who made a change: its own editor is not re-synced from the document (it already shows it). */
export type ChangeSource = 'draft' | 'colours' | 'panel' | 'load' | 'history';

export interface ChangeOptions {
  /** Consecutive changes with the same key within a second are one undo step (a slider drag). */
  coalesce?: string;
  source?: ChangeSource;
  /** Move the camera to the document's view (opening a file or a link). */
  applyView?: boolean;
  /** Not an undo step (the camera moving). */
  record?: boolean;
  /** Show the document even if it equals the current one (what it refers to changed: a new garment file). */
  force?: boolean;
}

/** What the studio tells the page: keep the controls in step, say what happened. */
export interface StudioUi {
  sync(doc: StudioDocument, source: ChangeSource): void;
  historyChanged(): void;
  /** An error (the status line, in the error colour) or a note (grey); '' clears it. */
  status(text: string, kind: 'error' | 'note'): void;
}

/** How long after the last change the document is written to storage and the URL, ms. */
const PERSIST_DELAY_MS = 250;

export function cmPerUvUnit(scene: StudioDocument['scene']['name']): number {
  return scene === 'garment' ? 100 : metresPerUv[scene] * 100; // a garment file's uvs are metres
}

export function lightingOf(doc: StudioDocument): LightingChoice {
  const s = doc.scene;
  return { lighting: s.lighting, keyAzimuthDeg: s.keyAzimuthDeg, keyElevationDeg: s.keyElevationDeg, background: s.background };
}

/**
 * Deep equality of two documents. A change spreads the document, so what it did not touch is the
 * same object and compares at once: a slider move never walks a 1024-end draft.
 */
function sameValue(a: unknown, b: unknown): boolean {
  if (a === b) return true;
  if (typeof a !== 'object' || typeof b !== 'object' || a === null || b === null || Array.isArray(a) !== Array.isArray(b)) return false;
  const ka = Object.keys(a);
  if (ka.length !== Object.keys(b).length) return false;
  return ka.every((k) => sameValue((a as Record<string, unknown>)[k], (b as Record<string, unknown>)[k]));
}

function message(e: unknown): string {
  return e instanceof Error ? e.message : String(e);
}

export class Studio {
  doc: StudioDocument;
  readonly history: History<StudioDocument>;
  /** The garment file shown by the `garment` scene, and the files it came from (kept for a reload). */
  garment: LoadedGarment | null = null;
  /** The wash map file last loaded (its pixels are not part of the document). */
  washFile: { name: string; pixels: WashPixels } | null = null;
  private washTexture: THREE.DataTexture | null = null;
  private washKey = '';
  private persistTimer: ReturnType<typeof setTimeout> | null = null;
  /** The scene must be built again even if its name did not change (a new garment file). */
  private sceneStale = false;
  /** Called when the scene is built anew with the document's animate flag (the cloth hooks on). */
  onAnimate: ((on: boolean) => void) | null = null;

  constructor(
    readonly viewport: Viewport,
    readonly material: WovenFabricMaterial,
    private readonly ui: StudioUi,
    initial: StudioDocument,
  ) {
    this.doc = initial;
    this.history = new History(initial);
  }

  /** Shows the first document (at start-up); a failure falls back to `fallback` and says why. */
  start(fallback: StudioDocument): void {
    try {
      this.show(this.doc, null, true);
    } catch (e) {
      this.ui.status(`${message(e)}; opened the default fabric instead`, 'error');
      this.doc = fallback;
      this.show(fallback, null, true);
    }
    this.history.reset(this.doc);
    this.ui.sync(this.doc, 'load');
    this.ui.historyChanged();
    this.persistSoon();
  }

  /**
   * Makes `next(doc)` the document. Returns false (and says why) when it cannot be shown; the
   * previous document then stays.
   */
  change(next: (doc: StudioDocument) => StudioDocument, label: string, opts: ChangeOptions = {}): boolean {
    const prev = this.doc;
    let doc: StudioDocument;
    try {
      doc = next(prev);
      // A change that changes nothing (a field's change event after its value was taken) is no undo step.
      if (!opts.force && sameValue(doc, prev)) return true;
      this.show(doc, prev, opts.applyView === true);
    } catch (e) {
      try {
        this.show(prev, null, false);
      } catch {
        // the previous document showed before; what failed now is reported below
      }
      this.ui.status(message(e), 'error');
      this.ui.sync(prev, 'history');
      return false;
    }
    this.doc = doc;
    if (opts.record !== false) this.history.push(doc, { label, ...(opts.coalesce ? { coalesce: opts.coalesce } : {}) });
    this.ui.sync(doc, opts.source ?? 'panel');
    this.ui.historyChanged();
    if (opts.record !== false) this.ui.status(this.material.bakePending ? 'baking the weave statistics…' : '', 'note');
    this.persistSoon();
    return true;
  }

  /** The camera moved: kept with the document (storage and URL), not an undo step. */
  setView(view: StudioDocument['view']): void {
    this.doc = { ...this.doc, view };
    this.persistSoon();
  }

  undo(): void {
    this.step(() => this.history.undo());
  }

  redo(): void {
    this.step(() => this.history.redo());
  }

  private step(move: () => StudioDocument | null): void {
    const prev = this.doc;
    const target = move();
    if (!target) return;
    // The camera stays where the user put it.
    const doc = { ...target, view: prev.view };
    try {
      this.show(doc, prev, false);
      this.doc = doc;
      this.ui.status('', 'note');
    } catch (e) {
      this.ui.status(message(e), 'error');
    }
    this.ui.sync(this.doc, 'history');
    this.ui.historyChanged();
    this.persistSoon();
  }

  /** Puts `doc` on screen; throws (having changed nothing that matters) when it cannot be shown. */
  private show(doc: StudioDocument, prev: StudioDocument | null, applyView: boolean): void {
    const fabric = fabricOf(doc, cmPerUvUnit(doc.scene.name));
    const m = this.material;
    if (doc.scene.name === 'garment' && !this.garment) throw new Error('there is no garment file to show: open one under Garment');
    const sceneChanged = !prev || prev.scene.name !== doc.scene.name || this.viewport.current === null || this.sceneStale;
    if (sceneChanged) {
      this.sceneStale = false;
      this.viewport.show({ name: doc.scene.name, garment: this.garment?.geometry ?? null, distance: 'far', view: doc.view, lighting: lightingOf(doc) });
      this.onAnimate?.(doc.scene.animate);
    }
    m.setFabric(fabric);
    if (m.aaMode !== doc.quality.aaMode) m.aaMode = doc.quality.aaMode;
    if (m.footprintSlices !== doc.quality.footprintSlices) m.footprintSlices = doc.quality.footprintSlices as typeof m.footprintSlices;
    if (m.footprintFilter !== doc.quality.footprintFilter) m.footprintFilter = doc.quality.footprintFilter;
    if (!sceneChanged) {
      if (!sameValue(lightingOf(doc), lightingOf(prev!))) this.viewport.setLighting(lightingOf(doc));
      if (applyView) this.viewport.setView(doc.view, 'far');
      if (prev!.scene.animate !== doc.scene.animate) this.onAnimate?.(doc.scene.animate);
    }
    this.showWash(doc, sceneChanged);
    this.viewport.syncSeedMaterial();
    this.viewport.invalidate();
  }

  /** A new garment file: kept for a reload where the browser allows, then shown. */
  async openGarment(loaded: LoadedGarment, files: readonly NamedBytes[]): Promise<void> {
    const previous = this.garment;
    this.garment = loaded;
    this.sceneStale = true;
    const shown = this.change((d) => ({ ...d, scene: { ...d.scene, name: 'garment' }, view: null }), `Open ${loaded.name}`, { applyView: true, force: true });
    if (!shown) {
      this.garment = previous;
      loaded.geometry.dispose();
      return;
    }
    if (previous && previous !== loaded) previous.geometry.dispose();
    let kept = '';
    try {
      await saveGarmentFiles(files.map((f) => ({ name: f.name, bytes: f.bytes })));
    } catch (e) {
      kept = ` (it will not survive a reload: ${message(e)})`;
    }
    this.ui.status(`${loaded.name}: ${loaded.summary}${kept}`, kept ? 'error' : 'note');
  }

  // ---- the wash: its map is made from the document's wash and the scene's uv range

  private washLayout(doc: StudioDocument): WashLayout {
    if (doc.scene.name !== 'garment') return sceneWashLayout(doc.scene.name);
    if (!this.garment) throw new Error('no garment file is loaded');
    return { bounds: this.garment.uvBounds };
  }

  /** The wash of the document at strength 1 over the scene's uv range; throws for a file that does not fit it. */
  private makeWash(doc: StudioDocument): WashMap | null {
    const w = doc.wash;
    if (w.mode === 'off') return null;
    const { bounds, regions } = this.washLayout(doc);
    if (w.mode === 'seed') return generateWash({ ...washSizeFor(bounds), seed: w.seed, regions, bounds });
    if (!this.washFile) throw new Error('choose a PNG or JPEG wash map file first (a wash map is not kept across a reload)');
    return washFromPixels(this.washFile.pixels, this.washFile.name, { uvBounds: bounds }).map;
  }

  /** The wash map at strength 1, and what it was made from. */
  private washMap: { key: string; map: WashMap | null } | null = null;

  /** Shows the document's wash; `rebuild`: the scene changed, so the map is made again over its uv range. */
  private showWash(doc: StudioDocument, rebuild: boolean): void {
    const w = doc.wash;
    const mapKey = `${doc.scene.name}:${w.mode}:${w.seed}:${this.washFile?.name ?? ''}`;
    const key = `${mapKey}:${w.strength}`;
    if (!rebuild && key === this.washKey) return;
    if (rebuild || this.washMap?.key !== mapKey) this.washMap = { key: mapKey, map: this.makeWash(doc) };
    const map = this.washMap.map;
    const old = this.washTexture;
    this.washTexture = map ? createWashTexture(scaleWash(map, w.strength)) : null;
    this.material.setWash(this.washTexture, map?.bounds);
    old?.dispose();
    this.washKey = key;
  }

  // ---- keeping the document: local storage and the URL, a moment after the last change

  private persistSoon(): void {
    if (this.persistTimer) clearTimeout(this.persistTimer);
    this.persistTimer = setTimeout(() => void this.persistNow(), PERSIST_DELAY_MS);
  }

  /** Writes the document to local storage and the URL now (the tests and the share button wait for it). */
  async persistNow(): Promise<void> {
    if (this.persistTimer) clearTimeout(this.persistTimer);
    this.persistTimer = null;
    const doc = this.doc;
    const stored = saveToStorage(window.localStorage, doc);
    if (typeof stored === 'string') this.ui.status(stored, 'error');
    const hash = await documentToHash(doc);
    if (doc === this.doc) history.replaceState(null, '', `${location.pathname}${location.search}${hash}`);
  }
}
