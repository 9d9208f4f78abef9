import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { parameterTableMarkdown } from '../../src/model/paramsTable.ts';

describe('docs/MODEL.md parameter table', () => {
  it('is the one generated from the parameter declaration (regenerate it if this fails)', () => {
    const doc = readFileSync(new URL('../../docs/MODEL.md', import.meta.url), 'utf8');
    expect(doc).toContain(parameterTableMarkdown());
  });
});
