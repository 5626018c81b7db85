// The page's side of the painter's protocol (docs/painter-protocol.md,
// version 2): one WebSocket beside the page, requests with ids, and their replies
// matched back to them. It knows which reply ends which request and pairs each
// `frame` message with the binary message of its pixels, which it asks for as
// runs of equal pixels and decodes; what a reply means to the page is the
// handlers' business.
//
// createClient(events):
//   events.handlers[type](message, record): each text reply but `frame`; record is
//     the request it answers (undefined for one the page did not send);
//   events.frame(message, pixels, record): a frame and its RGBA8 pixels (an
//     ArrayBuffer of width × height × 4 bytes);
//   events.error(text): the server broke the protocol (not an `error` reply);
//   events.open(), events.close(closeEvent), events.after(): after each message.
// A record is { id, type, start (performance.now()), expectsFrame }; handlers may
// add fields to it (the latency readout does).

// Replies that end a request, besides its frame: `state` ends one that renders
// nothing; `saved` does not (a `state` may follow it, and a later reply settles it).
const ENDS = {
  state: (record) => !record.expectsFrame,
  pick: () => true,
  exported: () => true,
  error: () => true,
};

// Pixels of a frame in `encoding` ("raw" or "runs", the frame message's) as
// RGBA8, width × height × 4 bytes; null when they do not make that image.
// "runs": 8-byte records, a little-endian uint32 count then R, G, B, A, in
// row-major order (docs/painter-protocol.md, "Frame encodings").
export function decodeFrame(encoding, buffer, width, height) {
  const pixels = width * height;
  if (encoding === 'raw' || encoding === undefined) return buffer.byteLength === pixels * 4 ? buffer : null;
  if (encoding !== 'runs' || buffer.byteLength % 8 !== 0) return null;
  const records = new DataView(buffer);
  const words = new Uint32Array(buffer);  // R, G, B, A of record k at words[2k + 1], in memory order
  const out = new Uint32Array(pixels);
  let at = 0;
  for (let k = 0; k < buffer.byteLength / 8; k += 1) {
    const count = records.getUint32(8 * k, true);
    if (count === 0 || at + count > pixels) return null;
    out.fill(words[2 * k + 1], at, at + count);
    at += count;
  }
  return at === pixels ? out.buffer : null;
}

// Every render is asked for as runs (the page decodes them): a toon frame is a
// few percent of its raw size.
function withRuns(type, fields) {
  if (type === 'render') return { ...fields, encoding: 'runs' };
  if (fields.render) return { ...fields, render: { ...fields.render, encoding: 'runs' } };
  return fields;
}

export function createClient(events) {
  let socket = null;
  let connected = false;
  let nextId = 1;
  // id -> record: replies echo the id.
  const pending = new Map();
  // Requests in flight that end with a frame; a plain render waits until there are none.
  let framesPending = 0;
  // The `frame` message whose pixels are the next binary message.
  let frameMessage = null;

  // Sends a request; its record, or null when not connected. A request that
  // carries `render` (or is one) ends with a frame.
  function request(type, fields = {}) {
    if (!connected) return null;
    const id = nextId++;
    socket.send(JSON.stringify({ type, id, ...withRuns(type, fields) }));
    const record = { id, type, start: performance.now(), expectsFrame: type === 'render' || 'render' in fields };
    pending.set(id, record);
    if (record.expectsFrame) framesPending++;
    return record;
  }

  function finish(id) {
    const record = pending.get(id);
    if (!record) return;
    pending.delete(id);
    if (record.expectsFrame) framesPending--;
  }

  // Replies come in request order, so a reply to id N means every earlier request has had all
  // of its replies: one whose frame never came must not hold the render queue forever.
  function settleBefore(id) {
    for (const key of pending.keys()) {
      if (key >= id) break;
      finish(key);
    }
  }

  function onText(text) {
    let message;
    try {
      message = JSON.parse(text);
    } catch {
      events.error(`the server sent a message that is not JSON: ${text.slice(0, 80)}`);
      return;
    }
    if (Number.isInteger(message.id)) settleBefore(message.id);
    if (message.type === 'frame') {
      frameMessage = message;
      return;
    }
    const handler = events.handlers[message.type];
    if (!handler) {
      events.error(`the server sent an unknown message type: ${message.type}`);
      return;
    }
    const record = pending.get(message.id);
    handler(message, record);
    if (record && ENDS[message.type]?.(record)) finish(record.id);
  }

  function onPixels(buffer) {
    const message = frameMessage;
    frameMessage = null;
    if (!message) {
      events.error('the server sent pixels without a frame message');
      return;
    }
    // The image's own size (before-after is twice the state's width).
    const { width, height } = message;
    const pixels = decodeFrame(message.encoding, buffer, width, height);
    if (!pixels) {
      events.error(`frame ${message.frame}: ${buffer.byteLength} bytes of ${message.encoding} pixels do not make ${width} × ${height}`);
      finish(message.id);
      return;
    }
    const record = pending.get(message.id);
    events.frame(message, pixels, record);
    if (record) finish(record.id);
  }

  function onMessage(event) {
    if (event.data instanceof ArrayBuffer) onPixels(event.data);
    else onText(event.data);
    events.after();
  }

  function onClose(event) {
    connected = false;
    pending.clear();
    framesPending = 0;
    frameMessage = null;
    events.close(event);
  }

  // The WebSocket is at ws beside the page (/TOKEN/ws): relative, so the token comes along.
  function connect() {
    const url = new URL('ws', location.href);
    url.protocol = url.protocol === 'https:' ? 'wss:' : 'ws:';
    socket = new WebSocket(url);
    socket.binaryType = 'arraybuffer';
    socket.addEventListener('open', () => {
      connected = true;
      events.open();
    });
    socket.addEventListener('message', onMessage);
    socket.addEventListener('close', onClose);
  }

  return {
    connect,
    request,
    get connected() {
      return connected;
    },
    get framesPending() {
      return framesPending;
    },
    isPending: (id) => pending.has(id),
  };
}
