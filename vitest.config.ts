import { defineConfig } from 'vitest/config';

export default defineConfig({
  test: {
    include: ['test/**/*.test.ts'],
    testTimeout: 120000,
    hookTimeout: 120000,
    // Two cores, one browser at a time: browser tests must not run in parallel.
    fileParallelism: false,
  },
});
