// The studio's file readers refuse a file over its limit from its size alone, before reading a byte.
import { describe, expect, it } from 'vitest';
import { fileBytes, readText, readWashImage } from '../../src/studio/files.ts';

/** A File that claims `size` bytes and fails if anything reads it. */
function hugeFile(name: string, size: number): File {
  const file = new File([], name);
  Object.defineProperty(file, 'size', { value: size });
  file.arrayBuffer = () => Promise.reject(new Error(`${name} was read`));
  return file;
}

const MiB = 1024 * 1024;

describe('studio file limits', () => {
  it('a garment over 128 MiB, alone or with its buffers', async () => {
    await expect(fileBytes([hugeFile('grid.obj', 135 * MiB)])).rejects.toThrow('grid.obj is 135 MiB, over the limit of 128 MiB');
    await expect(fileBytes([hugeFile('a.gltf', 1 * MiB), hugeFile('a.bin', 128 * MiB)])).rejects.toThrow('2 garment files together is 129 MiB, over the limit of 128 MiB');
  });

  it('a wash map over 64 MiB, a WIF over 16 MiB, a fabric JSON over 32 MiB', async () => {
    await expect(readWashImage(hugeFile('wash.png', 65 * MiB))).rejects.toThrow('wash.png is 65 MiB, over the limit of 64 MiB');
    await expect(readText(hugeFile('draft.wif', 17 * MiB))).rejects.toThrow('draft.wif is 17 MiB, over the limit of 16 MiB');
    await expect(readText(hugeFile('fabric.json', 33 * MiB))).rejects.toThrow('fabric.json is 33 MiB, over the limit of 32 MiB');
  });
});
