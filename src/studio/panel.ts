// The studio's panel and toolbar, wired to the controller: each control turns a user's action into
// one `studio.change` (a new document, one undo step), and `sync` shows a document in every control.
// The weave's draft editor and the colour editor are components of their own (src/studio/draft/,
// src/studio/colours/); this file places them, the density in real units, the yarn (from the
// parameter declaration), the garment and wash, the light, and the advanced fold. The file actions
// (open, save, share, export) are in actions.ts.
import { draftSize, FOOTPRINT_FILTER_CHOICES, FOOTPRINT_SLICE_CHOICES, CM_PER_INCH, expandSequence, presetLabels, presetNames, type PresetName } from '../model/index.ts';
import { aaModes, aaModeSpecs, debugViews, type AaMode, type DebugView } from '../three/WovenFabricMaterial.ts';
import { distances, garmentScenes, sceneNames, type Distance } from '../three/scenes/index.ts';
import { ColourEditor } from './colours/ColourEditor.ts';
import { DraftEditor } from './draft/DraftEditor.ts';
import { documentFromPreset, type StudioDocument } from './document.ts';
import { activeColourway } from './colourways.ts';
import { backgroundLabels, backgroundNames, lightingNames, lightingSetups, type BackgroundName, type LightingName } from './lighting.ts';
import { buildParamControls, fillSelect, yarnKeysOf, type ParamControls, type YarnKey } from './paramControls.ts';
import type { ChangeSource, Studio, StudioUi } from './studio.ts';
import { readGarment, fileBytes, readWashImage } from './files.ts';

const $ = <T extends HTMLElement>(id: string) => {
  const el = document.getElementById(id);
  if (!el) throw new Error(`the studio page has no #${id}`);
  return el as T;
};

const distanceLabels: Record<Distance, string> = { near: 'Close-up', mid: 'Mid', far: 'Whole' };
const sceneLabels: Record<string, string> = { drape: 'Drape over a box', sphere: 'Sphere', plane: 'Flat, to the horizon', jeans: 'Jeans', garment: 'Your garment' };

function lengthText(cm: number): string {
  if (cm < 1) return `${+(cm * 10).toPrecision(2)} mm`;
  if (cm < 100) return `${+cm.toPrecision(3)} cm`;
  return `${+(cm / 100).toPrecision(3)} m`;
}

export class StudioPanel implements StudioUi {
  private studio!: Studio;
  private readonly yarn: ParamControls;
  private readonly advanced: ParamControls;
  readonly draftEditor: DraftEditor;
  readonly colourEditor: ColourEditor;
  private readonly statusLine = $<HTMLParagraphElement>('status');

  constructor() {
    const onYarn = (key: YarnKey, value: number | string) =>
      this.studio.change((d) => ({ ...d, yarn: { ...d.yarn, [key]: value } }), `Change ${key}`, { coalesce: `yarn:${key}` });
    this.yarn = buildParamControls($('yarn-params'), yarnKeysOf('yarn'), onYarn);
    this.advanced = buildParamControls($('advanced-params'), yarnKeysOf('advanced'), onYarn);
    this.draftEditor = new DraftEditor({
      container: $('draft-editor'),
      onChange: (draft) => this.studio.change((d) => ({ ...d, draft }), 'Weave edit', { source: 'draft', coalesce: 'draft' }),
      onError: (m) => this.status(m, 'error'),
    });
    this.colourEditor = new ColourEditor({
      container: $('colour-editor'),
      onChange: (colourways) => this.studio.change((d) => ({ ...d, colourways }), 'Colour change', { source: 'colours', coalesce: 'colours' }),
      onError: (m) => this.status(m, 'error'),
    });
    fillSelect($('preset'), presetNames, (v) => presetLabels[v as PresetName], true);
    fillSelect($('scene'), [...sceneNames, ...garmentScenes], (v) => sceneLabels[v] ?? v);
    fillSelect($('lighting'), lightingNames, (v) => lightingSetups[v as LightingName].label);
    fillSelect($('background'), backgroundNames, (v) => backgroundLabels[v as BackgroundName]);
    fillSelect($('aa'), aaModes, (v) => aaModeSpecs[v as AaMode].label);
    fillSelect($('slices'), FOOTPRINT_SLICE_CHOICES.map(String), (v) => (v === '1' ? '1 (off)' : v));
    fillSelect($('footprint-filter'), FOOTPRINT_FILTER_CHOICES, (v) => (v === 'box' ? 'the pixel (sharper)' : 'low-pass (less moiré)'));
    fillSelect($('debug'), debugViews, (v) => (v === 'lod' ? 'level of detail / footprint' : 'shaded'));
    const buttons = $('distances');
    for (const d of [...distances].reverse()) {
      const b = document.createElement('button');
      b.type = 'button';
      b.dataset.distance = d;
      b.textContent = distanceLabels[d];
      b.addEventListener('click', () => this.showDistance(d));
      buttons.append(b);
    }
  }

  /** Connects the controls to the controller (once, before the first document shows). */
  attach(studio: Studio): void {
    this.studio = studio;
    const change = studio.change.bind(studio);
    $<HTMLInputElement>('fabric-name').addEventListener('change', (e) => {
      const name = (e.target as HTMLInputElement).value.trim();
      change((d) => ({ ...d, name: name || d.name }), 'Rename the fabric');
    });
    $<HTMLSelectElement>('preset').addEventListener('change', (e) => {
      const select = e.target as HTMLSelectElement;
      const name = select.value as PresetName;
      select.value = '';
      if (!name) return;
      const label = presetLabels[name];
      if (change((d) => ({ ...documentFromPreset(name), scene: d.scene, view: d.view, quality: d.quality, units: d.units, wash: d.wash }), `Start from ${label}`)) {
        this.status(`Started from ${label}: its weave, colours and yarn replaced yours (Undo brings them back)`, 'note');
      }
    });
    const density = (key: 'endsPerCm' | 'picksPerCm', input: HTMLInputElement) => {
      const v = Number(input.value);
      const perCm = studio.doc.units === 'inch' ? v / CM_PER_INCH : v;
      if (input.value.trim() === '' || !(perCm > 0)) {
        this.status(`${key === 'endsPerCm' ? 'ends' : 'picks'}: "${input.value}" is not a positive number`, 'error');
        const cm = studio.doc.density[key];
        input.value = String(+(studio.doc.units === 'inch' ? cm * CM_PER_INCH : cm).toPrecision(4));
        return;
      }
      change((d) => ({ ...d, density: { ...d.density, [key]: +perCm.toPrecision(6) } }), 'Change the density');
    };
    $<HTMLInputElement>('ends').addEventListener('change', (e) => density('endsPerCm', e.target as HTMLInputElement));
    $<HTMLInputElement>('picks').addEventListener('change', (e) => density('picksPerCm', e.target as HTMLInputElement));
    $<HTMLSelectElement>('units').addEventListener('change', (e) => change((d) => ({ ...d, units: (e.target as HTMLSelectElement).value as 'cm' | 'inch' }), 'Change the units'));

    $<HTMLSelectElement>('scene').addEventListener('change', (e) => {
      const name = (e.target as HTMLSelectElement).value as StudioDocument['scene']['name'];
      change((d) => ({ ...d, scene: { ...d.scene, name }, view: null }), `Show on ${sceneLabels[name] ?? name}`);
    });
    $<HTMLInputElement>('garment-file').addEventListener('change', async (e) => {
      const input = e.target as HTMLInputElement;
      const files = [...(input.files ?? [])];
      input.value = ''; // the same file can be chosen again
      if (files.length === 0) return;
      try {
        const bytes = await fileBytes(files);
        await studio.openGarment(await readGarment(bytes), bytes);
      } catch (err) {
        this.status(err instanceof Error ? err.message : String(err), 'error');
      }
    });
    const wash = (w: Partial<StudioDocument['wash']>, label: string, coalesce?: string) => change((d) => ({ ...d, wash: { ...d.wash, ...w } }), label, coalesce ? { coalesce } : {});
    $<HTMLSelectElement>('wash-mode').addEventListener('change', (e) => wash({ mode: (e.target as HTMLSelectElement).value as StudioDocument['wash']['mode'] }, 'Change the wash'));
    $<HTMLInputElement>('wash-seed').addEventListener('change', (e) => {
      const text = (e.target as HTMLInputElement).value;
      const seed = Number(text);
      if (text.trim() === '' || !Number.isSafeInteger(seed) || seed < 0) {
        this.status(`wash pattern number: "${text}" is not a whole number from 0 up`, 'error');
        (e.target as HTMLInputElement).value = String(studio.doc.wash.seed);
        return;
      }
      wash({ mode: 'seed', seed }, 'Change the wash');
    });
    $<HTMLInputElement>('wash-strength').addEventListener('input', (e) => wash({ strength: Number((e.target as HTMLInputElement).value) }, 'Change the wash strength', 'wash-strength'));
    $<HTMLInputElement>('wash-file').addEventListener('change', async (e) => {
      const input = e.target as HTMLInputElement;
      const file = input.files?.[0];
      input.value = '';
      if (!file) return;
      const previous = studio.washFile;
      try {
        studio.washFile = { name: file.name, pixels: await readWashImage(file) };
        if (!wash({ mode: 'file' }, `Wash map ${file.name}`)) studio.washFile = previous;
      } catch (err) {
        studio.washFile = previous;
        this.status(err instanceof Error ? err.message : String(err), 'error');
      }
    });

    const scene = (s: Partial<StudioDocument['scene']>, label: string, coalesce?: string) => change((d) => ({ ...d, scene: { ...d.scene, ...s } }), label, coalesce ? { coalesce } : {});
    $<HTMLSelectElement>('lighting').addEventListener('change', (e) => scene({ lighting: (e.target as HTMLSelectElement).value as LightingName }, 'Change the lighting'));
    $<HTMLSelectElement>('background').addEventListener('change', (e) => scene({ background: (e.target as HTMLSelectElement).value as BackgroundName }, 'Change the background'));
    $<HTMLInputElement>('key-azimuth').addEventListener('input', (e) => scene({ keyAzimuthDeg: Number((e.target as HTMLInputElement).value) }, 'Turn the key light', 'key-azimuth'));
    $<HTMLInputElement>('key-elevation').addEventListener('input', (e) => scene({ keyElevationDeg: Number((e.target as HTMLInputElement).value) }, 'Raise the key light', 'key-elevation'));
    $('animate').addEventListener('click', () => scene({ animate: !studio.doc.scene.animate }, studio.doc.scene.animate ? 'Stop the animation' : 'Animate the cloth'));

    const quality = (q: Partial<StudioDocument['quality']>, label: string) => change((d) => ({ ...d, quality: { ...d.quality, ...q } }), label);
    $<HTMLSelectElement>('aa').addEventListener('change', (e) => quality({ aaMode: (e.target as HTMLSelectElement).value as AaMode }, 'Change the filtering'));
    $<HTMLSelectElement>('slices').addEventListener('change', (e) => quality({ footprintSlices: Number((e.target as HTMLSelectElement).value) as StudioDocument['quality']['footprintSlices'] }, 'Change the footprint slices'));
    $<HTMLSelectElement>('footprint-filter').addEventListener('change', (e) => quality({ footprintFilter: (e.target as HTMLSelectElement).value as StudioDocument['quality']['footprintFilter'] }, 'Change the footprint filter'));
    $<HTMLSelectElement>('debug').addEventListener('change', (e) => {
      studio.material.debugView = (e.target as HTMLSelectElement).value as DebugView;
      studio.viewport.invalidate();
    });

    $('undo').addEventListener('click', () => studio.undo());
    $('redo').addEventListener('click', () => studio.redo());
    window.addEventListener('keydown', (e) => {
      const target = e.target as HTMLElement;
      if (target instanceof HTMLInputElement && (target.type === 'text' || target.type === 'number')) return; // the field's own undo
      if (!(e.ctrlKey || e.metaKey) || e.altKey) return;
      const key = e.key.toLowerCase();
      if (key === 'z' && !e.shiftKey) studio.undo();
      else if ((key === 'z' && e.shiftKey) || key === 'y') studio.redo();
      else return;
      e.preventDefault();
    });
  }

  /** The camera to the scene's pose at `distance` (a view change: no undo step). */
  private showDistance(distance: Distance): void {
    const v = this.studio.viewport;
    v.setView(null, distance);
    this.studio.setView(v.view);
  }

  status(text: string, kind: 'error' | 'note'): void {
    this.statusLine.className = kind === 'note' ? 'ok' : '';
    this.statusLine.textContent = text;
  }

  historyChanged(): void {
    const h = this.studio.history;
    const undo = $<HTMLButtonElement>('undo');
    const redo = $<HTMLButtonElement>('redo');
    undo.disabled = !h.canUndo;
    redo.disabled = !h.canRedo;
    undo.title = h.canUndo ? `Undo: ${h.undoLabel ?? 'the last change'} (Ctrl+Z)` : 'Nothing to undo';
    redo.title = h.canRedo ? `Redo: ${h.redoLabel ?? 'the change'} (Ctrl+Shift+Z)` : 'Nothing to redo';
  }

  sync(doc: StudioDocument, source: ChangeSource): void {
    const setValue = (id: string, v: string) => {
      const el = $<HTMLInputElement | HTMLSelectElement>(id);
      // A field the user is typing in keeps their text, unless the document was put back (an undo, a refused change).
      if (el.value !== v && (source === 'history' || document.activeElement !== el)) el.value = v;
    };
    setValue('fabric-name', doc.name);
    document.title = `${doc.name} – Weft studio`;
    if (source !== 'draft') this.draftEditor.setDraft(doc.draft);
    if (source !== 'colours') this.colourEditor.set(doc.colourways);
    const colourway = activeColourway(doc.colourways);
    const warp = expandSequence(colourway.warpColours, colourway.warpDiffuse, doc.yarn.warpSpecular).diffuse;
    const weft = expandSequence(colourway.weftColours, colourway.weftDiffuse, doc.yarn.weftSpecular).diffuse;
    this.draftEditor.setColours(warp, weft);

    const inch = doc.units === 'inch';
    const per = (cm: number) => String(+(inch ? cm * CM_PER_INCH : cm).toPrecision(4));
    setValue('ends', per(doc.density.endsPerCm));
    setValue('picks', per(doc.density.picksPerCm));
    $('ends-label').textContent = inch ? 'Ends per inch (epi)' : 'Ends per cm';
    $('picks-label').textContent = inch ? 'Picks per inch (ppi)' : 'Picks per cm';
    setValue('units', doc.units);
    const size = draftSize(doc.draft);
    const w = size.ends / doc.density.endsPerCm;
    const h = size.picks / doc.density.picksPerCm;
    $('repeat-size').textContent = `One repeat: ${size.ends} ends × ${size.picks} picks, ${lengthText(w)} × ${lengthText(h)} of cloth.`;

    this.yarn.sync(doc.yarn);
    this.advanced.sync(doc.yarn);
    setValue('scene', doc.scene.name);
    const garmentOption = $<HTMLSelectElement>('scene').querySelector<HTMLOptionElement>('option[value="garment"]');
    const garment = this.studio?.garment;
    if (garment && !garmentOption) {
      const o = document.createElement('option');
      o.value = 'garment';
      $<HTMLSelectElement>('scene').append(o);
    }
    const option = $<HTMLSelectElement>('scene').querySelector<HTMLOptionElement>('option[value="garment"]');
    if (option) option.textContent = garment ? `Your garment: ${garment.name}` : 'Your garment';
    setValue('scene', doc.scene.name);
    setValue('wash-mode', doc.wash.mode);
    setValue('wash-seed', String(doc.wash.seed));
    setValue('wash-strength', String(doc.wash.strength));
    setValue('lighting', doc.scene.lighting);
    setValue('background', doc.scene.background);
    setValue('key-azimuth', String(Math.round(doc.scene.keyAzimuthDeg)));
    setValue('key-elevation', String(Math.round(doc.scene.keyElevationDeg)));
    $('key-azimuth-value').textContent = `${Math.round(doc.scene.keyAzimuthDeg)}°`;
    $('key-elevation-value').textContent = `${Math.round(doc.scene.keyElevationDeg)}°`;
    const drape = doc.scene.name === 'drape';
    const animate = $<HTMLButtonElement>('animate');
    animate.setAttribute('aria-pressed', String(doc.scene.animate && drape));
    animate.disabled = !drape;
    $<HTMLButtonElement>('reset-cloth').disabled = !drape;
    setValue('aa', doc.quality.aaMode);
    setValue('slices', String(doc.quality.footprintSlices));
    setValue('footprint-filter', doc.quality.footprintFilter);
  }
}
