// The timeline: the frame slider, one tick per keyframe under it (time keyframes,
// and in green the frames light keys were painted at; a click goes there), and
// playback. While playing, the next frame is asked for as soon as the last one is
// shown, and it is the frame the clock says, so a slow render drops frames rather
// than slowing time; a render quicker than 1 / fps waits for the next frame's time.
//
// createTimeline(page, { client, isCurrent, pump }): isCurrent() says whether the
// render last asked for is the wanted one; pump() moves everything on.

export function createTimeline(page, { client, isCurrent, pump }) {
  const { $ } = page;
  let playing = false;
  let playStart = 0;
  let playTimer = 0;

  const frame = () => Number($('frame').value);

  function showLabel() {
    const last = page.state ? Math.max(0, page.state.frame_count - 1) : 0;
    $('frame-label').textContent = `frame ${frame()} / ${last}`;
  }

  function setFrame(f) {
    $('frame').value = String(f);
    showLabel();
  }

  // One tick per keyframe, at the thumb's centre for that frame (the CSS insets #keyframes
  // by half the thumb's width).
  function showKeyframes() {
    const state = page.state;
    const last = Math.max(1, state.frame_count - 1);
    const tick = (f, className, title) => {
      const element = document.createElement('span');
      element.className = className;
      element.dataset.frame = String(f);
      element.style.left = `${(f / last) * 100}%`;
      element.title = title;
      return element;
    };
    $('keyframes').replaceChildren(
      ...state.keyframes.map((f) => tick(f, 'keyframe', `keyframe ${f}`)),
      ...(state.light_keys ?? []).map((k) => tick(k.frame, 'keyframe light-key', `light ${k.light} key painted at frame ${k.frame}, direction [${k.direction.map((x) => x.toFixed(3)).join(', ')}]`)),
    );
  }

  // The slider's range and ticks for the session as it is.
  function show() {
    $('play').disabled = !client.connected || page.state.frame_count < 2;
    $('frame').max = String(Math.max(0, page.state.frame_count - 1));
    showLabel();
    showKeyframes();
  }

  function setPlaying(on) {
    const state = page.state;
    playing = on && client.connected && state !== null && state.frame_count > 1;
    clearTimeout(playTimer);
    $('play').textContent = playing ? '❚❚' : '▶';
    $('play').setAttribute('aria-label', playing ? 'pause' : 'play');
    // The clock starts at the frame on the slider, so play resumes where it stopped.
    if (playing) playStart = performance.now() - (frame() / state.fps) * 1000;
  }

  function step() {
    if (!playing || client.framesPending > 0) return;
    const { fps, frame_count: count } = page.state;
    const elapsed = ((performance.now() - playStart) / 1000) * fps;
    const next = Math.floor(elapsed) % count;
    if (next !== frame()) {
      setFrame(next);
      return;
    }
    if (!isCurrent()) return;
    clearTimeout(playTimer);
    playTimer = setTimeout(pump, Math.max(1, ((Math.floor(elapsed) + 1 - elapsed) / fps) * 1000));
  }

  $('frame').addEventListener('input', () => {
    setPlaying(false);
    showLabel();
    pump();
  });
  $('keyframes').addEventListener('click', (event) => {
    const t = event.target.closest('.keyframe');
    if (!t || !page.state) return;
    setPlaying(false);
    setFrame(Number(t.dataset.frame));
    pump();
  });
  $('play').addEventListener('click', () => {
    setPlaying(!playing);
    pump();
  });

  return { frame, setFrame, show, setPlaying, step };
}
