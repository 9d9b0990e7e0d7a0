// The HMI is served by dockpilotd from web/dist on the API's own origin (no CORS, no proxy in
// production). `npm run dev` proxies /api to a daemon on 127.0.0.1:8080 for development.
import { defineConfig } from 'vite';

export default defineConfig({
  base: '/',
  build: { outDir: 'dist', emptyOutDir: true, sourcemap: true, target: 'es2020' },
  server: {
    proxy: { '/api': { target: 'http://127.0.0.1:8080', ws: true } },
  },
});
