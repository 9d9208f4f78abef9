/** The repository root (where package.json is), in a module of its own so that importing it loads nothing else. */
import { fileURLToPath } from 'node:url';

export const REPO_ROOT = fileURLToPath(new URL('../../', import.meta.url));
