// The studio's file actions: open a fabric (.json) or a weaving draft (.wif), save the fabric,
// share it as a link, and export a picture (PNG), the fabric (JSON) and its draft (WIF). A file
// that cannot be used leaves the fabric as it was and says, in one message, which file and what is
// wrong; the message clears with the next change that works.
import { densityOf, draftFromWif, draftToFabric, fabricToWif, readWif } from '../model/index.ts';
import { colourwayOf } from './colourways.ts';
import { documentFromJson, documentToJson, fabricOf, type StudioDocument } from './document.ts';
import { download, fileStem, readText } from './files.ts';
import { documentToHash } from './persist.ts';
import { checkSnapshotSize, snapshotPng } from './snapshot.ts';
import { cmPerUvUnit, type Studio } from './studio.ts';

function message(e: unknown): string {
  return e instanceof Error ? e.message : String(e);
}

/** The fabric of a WIF file laid over the document: its draft, colours and (where it gives it) density. */
export function documentWithWif(doc: StudioDocument, text: string, fileName: string): StudioDocument {
  const wif = readWif(text, fileName);
  const cm = cmPerUvUnit(doc.scene.name);
  const woven = draftToFabric(wif, fabricOf(doc, cm), cm, doc.density);
  const name = wif.title?.trim() || fileName.replace(/\.wif$/i, '');
  const density = densityOf(woven.params, cm);
  return {
    ...doc,
    name,
    draft: draftFromWif(wif),
    colourways: { list: [colourwayOf(woven.params, name)], active: 0 },
    // Rounded: a file's spacing in inches or decipoints comes back with float noise (22.000000000021874).
    density: { endsPerCm: +density.endsPerCm.toPrecision(6), picksPerCm: +density.picksPerCm.toPrecision(6) },
  };
}

/** Opens a .json fabric or a .wif draft; on any problem the fabric stays and the message names the file. */
export async function openFile(studio: Studio, file: File, report: (text: string) => void): Promise<void> {
  let next: StudioDocument;
  try {
    const text = await readText(file);
    if (/\.wif$/i.test(file.name) || /^\s*\[WIF\]/im.test(text.slice(0, 2000))) next = documentWithWif(studio.doc, text, file.name);
    else next = documentFromJson(text, file.name);
  } catch (e) {
    report(message(e));
    return;
  }
  if (next.scene.name === 'garment' && !studio.garment) next = { ...next, scene: { ...next.scene, name: 'drape' }, view: null };
  studio.change(() => next, `Open ${file.name}`, { source: 'load', applyView: true });
}

export function saveJson(studio: Studio): void {
  download(new Blob([documentToJson(studio.doc)], { type: 'application/json' }), `${fileStem(studio.doc.name)}.weft.json`);
}

export function saveWif(studio: Studio): void {
  const doc = studio.doc;
  const text = fabricToWif(fabricOf(doc, cmPerUvUnit(doc.scene.name)), { title: doc.name, density: doc.density });
  download(new Blob([text], { type: 'text/plain' }), `${fileStem(doc.name)}.wif`);
}

/** The picture, at the size of the export fields, supersampled as `weft render` does. */
export async function savePicture(studio: Studio, width: number, height: number, report: (text: string, kind: 'error' | 'note') => void): Promise<Blob | null> {
  try {
    checkSnapshotSize(width, height);
    report(`rendering a ${width} × ${height} picture…`, 'note');
    const blob = await snapshotPng(studio.viewport, width, height);
    download(blob, `${fileStem(studio.doc.name)}.png`);
    report(`saved a ${width} × ${height} picture`, 'note');
    return blob;
  } catch (e) {
    report(message(e), 'error');
    return null;
  }
}

/** A link that opens this fabric: copied where the browser lets the page, else shown to copy. */
export async function shareLink(studio: Studio, report: (text: string, kind: 'error' | 'note') => void): Promise<string> {
  await studio.persistNow();
  const url = `${location.origin}${location.pathname}${await documentToHash(studio.doc)}`;
  try {
    await navigator.clipboard.writeText(url);
    report('a link to this fabric is on the clipboard', 'note');
  } catch {
    report(`copy this link to share the fabric: ${url}`, 'note');
  }
  return url;
}
