import { defineConfig } from 'vite';

// The studio: `make studio` serves index.html (src/studio/) on http://127.0.0.1:5173.
export default defineConfig({
  root: '.',
  server: { host: '127.0.0.1', port: 5173, strictPort: true },
  optimizeDeps: { include: ['three', 'three/examples/jsm/controls/OrbitControls.js', 'three/examples/jsm/environments/RoomEnvironment.js'] },
  build: { outDir: 'dist/studio' },
});
