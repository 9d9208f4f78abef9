// Turns off zod's compiled parsers for pages under a Content-Security-Policy without
// 'unsafe-eval' (the studio's, index.html). zod builds an object schema's fast parser with
// `new Function` where it may, and finds out by trying as each schema is made; such a policy
// blocks the try and reports it as a violation (zod then parses without compiling, as here). The
// schemas are made when src/model is first imported, so a page loads this module first: it is
// index.html's first script.
import { z } from 'zod';

z.config({ jitless: true });
