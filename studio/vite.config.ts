import { defineConfig } from 'vitest/config';

// Static files only: `actorkit studio` (or any static server) serves dist/.
export default defineConfig({
  base: './',
  build: { outDir: 'dist', emptyOutDir: true, target: 'es2022', chunkSizeWarningLimit: 2000 },
  // The core's worker imports the core as a module, as the page does.
  worker: { format: 'es' },
  server: { host: '127.0.0.1', port: 5173 },
  test: { include: ['tests/**/*.test.ts'], testTimeout: 120_000, hookTimeout: 180_000, fileParallelism: false },
});
