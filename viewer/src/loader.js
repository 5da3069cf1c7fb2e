// Starts the viewer: unpacks the modules of window.__tetherplanLib (gzip, then base64),
// points their import specifiers (placeholders written by build.rs) at blob URLs, imports
// the viewer and hands it the page data. window.__tetherplan reports progress and every
// JavaScript error, for people and for the browser test.
(function () {
  'use strict';
  const state = (window.__tetherplan = { frames: 0, errors: [], ready: false });
  const report = (message) => {
    state.errors.push(message);
    const box = document.getElementById('error');
    if (box) {
      box.hidden = false;
      box.textContent = state.errors.join('\n');
    }
  };
  window.addEventListener('error', (e) => report('error: ' + (e.error && e.error.stack || e.message)));
  window.addEventListener('unhandledrejection', (e) =>
    report('unhandled rejection: ' + (e.reason && e.reason.stack || e.reason)));

  async function unpack(base64) {
    const bytes = Uint8Array.from(atob(base64), (c) => c.charCodeAt(0));
    const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream('gzip'));
    return new Response(stream).text();
  }

  const moduleUrl = (text) => URL.createObjectURL(new Blob([text], { type: 'text/javascript' }));

  async function start() {
    const lib = window.__tetherplanLib;
    if (!lib) {
      throw new Error('the viewer\'s JavaScript did not load (is three-lib.js beside the page?)');
    }
    const [core, three, controls, viewer] = await Promise.all(
      [lib.core, lib.three, lib.controls, lib.viewer].map(unpack));
    const coreUrl = moduleUrl(core);
    const threeUrl = moduleUrl(three.replaceAll("'__three_core__'", `'${coreUrl}'`));
    const controlsUrl = moduleUrl(controls.replaceAll("'__three__'", `'${threeUrl}'`));
    const viewerUrl = moduleUrl(viewer
      .replaceAll("'__three__'", `'${threeUrl}'`)
      .replaceAll("'__three_controls__'", `'${controlsUrl}'`));
    const data = JSON.parse(document.getElementById('tetherplan-data').textContent);
    const module = await import(viewerUrl);
    module.start(data, state);
  }

  start().catch((e) => report('cannot start the viewer: ' + (e && e.stack || e)));
})();
