// The stage: the view canvas that shows the server's frames 1:1, the overlay
// canvas above it kept at the same size, and the renders asked for. A render is
// sent only when the one wanted (frame, view, camera) differs from the last asked
// for, so a slider dragged over 50 frames costs as many renders as the server
// can turn round, not 50.
//
// createStage(page, { client, view, overlay, frame }): frame() is the slider's frame.

export function createStage(page, { client, view, overlay, frame }) {
  // willReadFrequently: frames only ever arrive as putImageData, and tests read them back.
  const context = view.getContext('2d', { willReadFrequently: true });
  const viewMode = () => page.$('view-mode').value;
  const wanted = () => ({ frame: frame(), view: viewMode(), camera: page.camera });
  const keyOf = (render) => JSON.stringify(render);
  // The render last asked for, as JSON.
  let lastKey = null;

  // A request that carries `render`, so its frame comes back with its reply.
  function send(type, fields, render) {
    const record = client.request(type, { ...fields, render });
    if (record) lastKey = keyOf(render);
    return record;
  }

  // The view and the overlay are always the frame's size, as attributes and in CSS: one canvas
  // pixel per CSS pixel, so pixels read back exactly and offsetX / width is the image's u.
  function resize(width, height) {
    for (const canvas of [view, overlay]) {
      if (canvas.width !== width) canvas.width = width;
      if (canvas.height !== height) canvas.height = height;
      canvas.style.width = `${width}px`;
      canvas.style.height = `${height}px`;
    }
  }

  return {
    viewMode,
    resize,
    send,
    // A session change at the wanted render.
    change: (type, fields = {}) => send(type, fields, wanted()),
    // The wanted render, unless it was the last asked for or frames are still coming.
    requestRender() {
      if (!page.state || !client.connected || client.framesPending > 0) return;
      const render = wanted();
      if (keyOf(render) === lastKey) return;
      lastKey = keyOf(render);
      client.request('render', render);
    },
    isCurrent: () => keyOf(wanted()) === lastKey,
    show(message, pixels) {
      resize(message.width, message.height);
      context.putImageData(new ImageData(new Uint8ClampedArray(pixels), message.width, message.height), 0, 0);
      page.lastFrame = message;
      page.hook.lastFrame = message;
      page.hook.framesShown++;
    },
    // Painting needs the single view on screen as well as chosen: before-after is twice as
    // wide, and its uv would not be the image's.
    canPaint: () =>
      client.connected && page.state !== null && page.lastFrame !== null && viewMode() !== 'before-after' && page.lastFrame.view !== 'before-after',
  };
}
