// The colour editor test page: mounts the editor in a studio-like panel on the tartan preset's
// colourway and records what it reports, for test/studio/components.test.ts to read.
import { presets } from '../../../src/model/presets.ts';
import { ColourEditor } from '../../../src/studio/colours/ColourEditor.ts';
import { colourwaysOf, type Colourways } from '../../../src/studio/colourways.ts';

export interface ColourEditorPage {
  /** Every onChange, in order. */
  changes: Colourways[];
  /** Every onError message, in order. */
  errors: string[];
  editor: ColourEditor;
  /** The colourways the page started with. */
  initial: Colourways;
}

const changes: Colourways[] = [];
const errors: string[] = [];
const editor = new ColourEditor({ container: document.getElementById('panel')!, onChange: (cw) => changes.push(cw), onError: (m) => errors.push(m) });
const initial = colourwaysOf(presets.tartan, 'Black Watch');
editor.set(initial);
(window as unknown as { colourEditorPage: ColourEditorPage }).colourEditorPage = { changes, errors, editor, initial };
