// The draft editor test page's entry: a DraftEditor on a 2/2 twill with stripes of colour, and
// window.draftTest holding it, every draft onChange gave (with the time from the last pointer
// press to the call, ms) and every onError message.
import { DraftEditor } from '../../../src/studio/draft/DraftEditor.ts';
import { twillDraft, type Draft } from '../../../src/model/draft.ts';

export interface DraftTestPage {
  editor: DraftEditor;
  changes: Draft[];
  /** Milliseconds from the last pointerdown to each onChange (NaN when no press came first). */
  latencies: number[];
  errors: string[];
}

declare global {
  interface Window {
    draftTest?: DraftTestPage;
  }
}

let pressedAt = NaN;
document.addEventListener('pointerdown', () => (pressedAt = performance.now()), { capture: true });
const changes: Draft[] = [];
const latencies: number[] = [];
const errors: string[] = [];
const editor = new DraftEditor({
  container: document.getElementById('editor')!,
  onChange: (d) => {
    changes.push(d);
    latencies.push(performance.now() - pressedAt);
  },
  onError: (m) => errors.push(m),
});
editor.setDraft(twillDraft(2, 2));
editor.setColours(['#8a2d2d', '#8a2d2d', '#e0c060', '#e0c060'], ['#2d4f8a']);
window.draftTest = { editor, changes, latencies, errors };
