// The solver's Web Worker: the same wasm module as the page (src/app/worker/web_worker.rs).
// The first message is the compiled module; then the finite-element tables shipped with the
// page (tables/manifest.json, unless the page's address says ?tables=build) are handed to it,
// and every later message is a job (CBOR bytes).
import init, { worker_add_table, worker_start, worker_message } from './gearscope.js';

let started = false;
self.onmessage = async (e) => {
  if (started) {
    worker_message(new Uint8Array(e.data));
    return;
  }
  started = true;
  await init(e.data ? { module_or_path: e.data } : undefined);
  if (!self.location.search.includes('tables=build')) {
    try {
      const r = await fetch('./tables/manifest.json');
      const files = r.ok ? (await r.json()).files : [];
      for (const f of files) {
        const t = await fetch('./tables/' + f);
        if (t.ok) worker_add_table(new Uint8Array(await t.arrayBuffer()));
      }
    } catch (err) {
      // No shipped tables: the solver builds them (slower first run, same result).
      console.log('gearscope: no finite-element tables shipped with the page: ' + err);
    }
  }
  worker_start();
};
