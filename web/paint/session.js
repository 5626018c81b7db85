// The session panel: the toolbar's undo, redo, save, export and "use this view"
// buttons, the strokes list (one record of report.json's `strokes` each), and the
// status bar (connection, latency, the error shown).
//
// createSessionPanel(page, { client }).

const fixed = (x, digits) => (typeof x === 'number' && Number.isFinite(x) ? x.toFixed(digits) : '—');
const ms = (x) => fixed(x, 1);

function span(className, text) {
  const element = document.createElement('span');
  element.className = className;
  element.textContent = text;
  return element;
}

// One stroke record in two lines: what it was and how it went, then where the time went.
function strokeItem(record, i) {
  const item = document.createElement('li');
  const refine = `refine ${record.refine_passes ?? '—'}${record.refinement ? ` ${record.refinement}` : ''}`;
  const head = [
    `${record.brush} ${record.channel} light ${record.light} frame ${record.frame}${record.key && record.key !== 'time' ? ` key ${record.key}${record.key === 'expression' ? ` (target ${record.morph_target})` : ''}` : ''}`,
    `|C| ${record.c_vertices} |D| ${record.d_vertices} l ${record.constraint_points}`,
    `${record.solver || '—'}`,
    refine,
    `C ok ${fixed(record.frac_C_ok, 3)} region error ${fixed(record.region_error, 3)}`,
  ].join(' · ');
  const t = record.ms ?? {};
  const times = ['pose', 'footprint', 'constraints', 'solve', 'evaluation', 'smoothing', 'transfer', 'total']
    .map((name) => `${name} ${fixed(t[name], 1)}`).join(' ');
  item.append(span('index', `#${record.index ?? i}`), span('head', head), document.createElement('br'), span('ms', `ms: ${times}`));
  // Sample points the edit did not reach (a mesh coarser than the brush): the session's
  // message, with the radius that would reach them.
  if (record.warning) {
    item.append(document.createElement('br'), span('warning', `⚠ ${record.warning}`));
    item.classList.add('coarse');
  }
  if (record.note) item.title = record.note;
  return item;
}

// A button that needs a server option: disabled, with a title naming the option, without it.
function optionButton(button, live, path, enabledTitle, missingTitle) {
  button.disabled = !live || path === null || path === undefined;
  button.title = path ? enabledTitle : missingTitle;
}

export function createSessionPanel(page, { client }) {
  const { $, hook } = page;
  // The request type of the error shown in #error (or null).
  let errorRequest = null;

  function status(text, title = '') {
    $('status').textContent = text;
    $('status').title = title;
  }

  function showStrokes() {
    const list = $('strokes');
    const grew = page.state.strokes.length > list.children.length;
    list.replaceChildren(...page.state.strokes.map(strokeItem));
    if (grew) $('strokes-panel').scrollTop = $('strokes-panel').scrollHeight;
  }

  function showUseView() {
    $('use-view').disabled = !client.connected || page.camera === null;
  }

  return {
    status,
    // The session's buttons and list as the state says.
    show() {
      const { state } = page;
      const live = client.connected;
      $('undo').disabled = !live || !state.can_undo;
      $('redo').disabled = !live || !state.can_redo;
      optionButton($('save'), live, state.log, `save the stroke log to ${state.log} (Ctrl+S)`, 'start locshade-paint with --log PATH to save the stroke log');
      optionButton($('export'), live, state.export, `export the edited scene to ${state.export}`, 'start locshade-paint with --export PATH to export the edited scene');
      $('save').classList.toggle('unsaved', state.log !== null && !state.saved);
      showUseView();
      showStrokes();
    },
    showUseView,
    // The error shown in #error, and the type of the request it refused (null: none, or
    // the server broke the protocol); a later success of that request clears it.
    showError(message, requestType = null) {
      $('error').textContent = message;
      errorRequest = requestType;
    },
    clearError() {
      $('error').textContent = '';
      errorRequest = null;
      hook.lastError = null;
    },
    errorRequest: () => errorRequest,
    // A stroke's `applied`: the stroke is in, its frame is on its way.
    showApplied(record, message) {
      record.applied = performance.now() - record.start;
      record.engine = message.record?.ms?.total ?? null;
      hook.latency = { applied: record.applied, engine: record.engine, shown: null };
      $('latency').textContent = `stroke applied in ${ms(record.applied)} ms (engine ${ms(record.engine)} ms), frame shown in … ms`;
    },
    // A request's frame is shown: from the request to now, and for a paint the stroke's share.
    showShown(record) {
      const shown = performance.now() - record.start;
      if (record.type === 'paint' && record.applied !== undefined) {
        hook.latency = { applied: record.applied, engine: record.engine, shown };
        $('latency').textContent = `stroke applied in ${ms(record.applied)} ms (engine ${ms(record.engine)} ms), frame shown in ${ms(shown)} ms`;
      } else {
        hook.latency = { applied: null, engine: null, shown };
        $('latency').textContent = `frame shown in ${ms(shown)} ms`;
      }
    },
    // Ctrl+S reaches here with the button disabled too: say why nothing happens.
    needsOption(path, option, what) {
      if (path) return true;
      if (page.state) status(`start locshade-paint with ${option} to ${what}`);
      return false;
    },
  };
}
