import { defineConfig } from 'vite';

// base './' makes the built site work from any sub-path of any static host.
export default defineConfig({
  root: '.',
  base: './',
  publicDir: 'public',
  worker: { format: 'es' },
  build: { outDir: 'dist', target: 'es2022', chunkSizeWarningLimit: 1500 },
  server: { host: '127.0.0.1' },
  test: {
    include: ['tests/web/**/*.test.ts'],
    environment: 'node',
    testTimeout: 60000,
  },
});
