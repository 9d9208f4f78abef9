// Regenerate the parameter table in docs/MODEL.md from the parameter declaration:
// `npm run docs:params`. test/model/paramsTable.test.ts fails when the two drift apart.
import { readFileSync, writeFileSync } from 'node:fs';
import { parameterTableMarkdown } from '../model/paramsTable.ts';

const MARKER = '<!-- parameter table:';

export function updateParameterTable(doc: string): string {
  const lines = doc.split('\n');
  const at = lines.findIndex((l) => l.startsWith(MARKER));
  if (at < 0) throw new Error(`docs/MODEL.md has no "${MARKER}" line`);
  let end = at + 1;
  while (end < lines.length && lines[end].startsWith('|')) end++;
  return [...lines.slice(0, at + 1), parameterTableMarkdown(), ...lines.slice(end)].join('\n');
}

const path = new URL('../../docs/MODEL.md', import.meta.url);
writeFileSync(path, updateParameterTable(readFileSync(path, 'utf8')));
console.log('docs/MODEL.md: parameter table updated');
