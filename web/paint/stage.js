// The stage: the view canvas that shows the server's frames, the overlay
// canvas above it kept at the same size, and the renders asked for. A render is
// sent only when the one wanted (frame, view, camera) differs from the last asked
// for, so a slider dragged over 50 frames costs as many renders as the server
// can turn round, not 50.
//
// createStage(page, { client, view, overlay, frame, stage }): frame() is the slider's
// frame; stage is the element the canvases sit in (their size follows its size).

export function createStage(page, { client, view, overlay, frame, stage }) {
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

  // The view and the overlay hold the frame's pixels (their width and height are the frame's,
  // so pixels read back exactly). On screen they are the frame's size, or smaller when the
  // stage is narrower or lower than the frame (never larger): the whole frame stays in view
  // beside the panels, and a pointer maps to the image through the same scale (stroke.js:
  // offsetX / clientWidth is the image's u).
  let size = [overlay.width, overlay.height];
  function fit() {
    const [width, height] = size;
    let scale = 1;
    if (stage) {
      const style = getComputedStyle(stage);
      const padX = parseFloat(style.paddingLeft) + parseFloat(style.paddingRight);
      const padY = parseFloat(style.paddingTop) + parseFloat(style.paddingBottom);
      const note = page.$('view-note');
      const noteHeight = note && !note.hidden ? note.getBoundingClientRect().height : 0;
      const room = [stage.clientWidth - padX, stage.clientHeight - padY - noteHeight];
      if (room[0] > 0 && room[1] > 0) scale = Math.min(1, room[0] / width, room[1] / height);
    }
    for (const canvas of [view, overlay]) {
      canvas.style.width = `${width * scale}px`;
      canvas.style.height = `${height * scale}px`;
    }
    page.hook.viewScale = scale;
  }
  function resize(width, height) {
    for (const canvas of [view, overlay]) {
      if (canvas.width !== width) canvas.width = width;
      if (canvas.height !== height) canvas.height = height;
    }
    size = [width, height];
    fit();
  }
  if (stage && typeof ResizeObserver !== 'undefined') new ResizeObserver(fit).observe(stage);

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
