#!/usr/bin/env node
// The `weft` command: loads the TypeScript CLI through tsx's ESM loader.
import { fileURLToPath } from 'node:url';
import { register } from 'tsx/esm/api';

// Use the repository's tsconfig whatever the working directory is.
register({ tsconfig: fileURLToPath(new URL('../tsconfig.json', import.meta.url)) });
const { main } = await import('../src/cli/main.ts');
process.exitCode = await main(process.argv.slice(2));
// Done: whatever a library left open (a socket, a timer) must not keep the command alive.
setTimeout(() => process.exit(), 2000).unref();
