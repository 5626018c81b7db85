// The brush panel: the brush, channel, light and radius every stroke has, and
// the fields only some brushes take, built from the session's table
// (state.brushes, the engine's edit/brush_fields.h sent by the server), so the
// page shows and sends exactly what the stroke log accepts for the chosen
// brush. What stays here is presentation: which control a rule gets and its
// first value.
//
// createBrushPanel(page, { expression }): expression() is the morph target chosen
// for an expression key (a name, an index, or null).

// A length field (its default is the stroke's radius) gets a slider from 0, which stands
// for that default (the field is left out), to LENGTH_RANGE diagonals; the radius's own
// slider spans RADIUS, in diagonals too.
const LENGTH_RANGE = 0.2;
const RADIUS = { min: 0.005, max: 0.2, value: 0.04 };
// Number inputs without a range: their step, and the first value of a required one.
const NUMBER_STEP = 0.05;
const FIRST_VALUE = 0.3;
// A slider over a bounded number field.
const SLIDER_STEP = 0.01;

const isLength = (rule) => rule.default === 'radius';
const bounded = (rule) => rule.min !== null && rule.max !== null;

// " in (0, 1]", " >= 0", or "" for booleans and unbounded numbers.
function rangeText(rule) {
  if (rule.type === 'boolean') return '';
  if (bounded(rule)) return ` in ${rule.min_exclusive ? '(' : '['}${rule.min}, ${rule.max}${rule.max_exclusive ? ')' : ']'}`;
  if (rule.min !== null) return ` ${rule.min_exclusive ? '>' : '>='} ${rule.min}`;
  if (rule.max !== null) return ` ${rule.max_exclusive ? '<' : '<='} ${rule.max}`;
  return '';
}

// "strength: number in (0, 1], default 0.5": the rule as a tooltip.
function describeRule(rule) {
  const fallbacks = { radius: 'default: the radius', 'log.refine': 'default: the log’s refine' };
  const fallback = rule.required ? 'required' : fallbacks[rule.default] ?? `default ${rule.default}`;
  return `${rule.name}: ${rule.type}${rangeText(rule)}, ${fallback}`;
}

function setRange(input, min, max, value) {
  input.min = String(min);
  input.max = String(max);
  input.value = String(value);
}

// One field's control, as <label class="field" id="NAME-field"> around <input id="NAME">
// (and <output id="NAME-value"> beside a slider).
function fieldControl(rule, state, lengthScale) {
  const label = document.createElement('label');
  label.className = 'field';
  label.id = `${rule.name}-field`;
  label.title = describeRule(rule);
  const input = document.createElement('input');
  input.id = rule.name;
  if (rule.type === 'boolean') {
    input.type = 'checkbox';
    input.checked = rule.default === 'log.refine' ? Boolean(state.refine) : Boolean(rule.default);
    const span = document.createElement('span');
    span.append(input, ` ${rule.name}`);
    label.append(span);
    return label;
  }
  const slider = isLength(rule) || (rule.type === 'number' && bounded(rule));
  if (slider) {
    label.classList.add('slider');
    input.type = 'range';
    input.step = 'any';
    if (isLength(rule)) {
      setRange(input, rule.min ?? 0, LENGTH_RANGE * lengthScale, 0);
    } else {
      input.step = String(SLIDER_STEP);
      setRange(input, rule.min + (rule.min_exclusive ? SLIDER_STEP : 0), rule.max - (rule.max_exclusive ? SLIDER_STEP : 0), rule.default ?? rule.min);
    }
  } else {
    input.type = 'number';
    input.step = rule.type === 'integer' ? '1' : String(NUMBER_STEP);
    if (rule.min !== null) input.min = String(rule.min);
    if (rule.max !== null) input.max = String(rule.max);
    input.value = String(typeof rule.default === 'number' ? rule.default : FIRST_VALUE);
  }
  label.append(`${rule.name} `, input);
  if (slider) {
    const output = document.createElement('output');
    output.id = `${rule.name}-value`;
    output.htmlFor = rule.name;
    label.append(' ', output);
  }
  return label;
}

export function createBrushPanel(page, { expression }) {
  const { $ } = page;
  // name -> { name, boundary, fields } of state.brushes, in the table's order.
  let brushes = new Map();
  // Every field of the table, once, in its order.
  let rules = [];

  const chosen = () => brushes.get($('brush').value);

  // Show the values beside the sliders.
  function showValues() {
    $('radius-value').textContent = Number($('radius').value).toPrecision(3);
    for (const rule of rules) {
      const output = $(`${rule.name}-value`);
      if (!output) continue;
      const x = $(rule.name).valueAsNumber;
      output.textContent = isLength(rule) ? (x > 0 ? x.toPrecision(3) : '= radius') : x.toFixed(2);
    }
  }

  // Only the fields of the chosen brush.
  function showFields() {
    const names = new Set((chosen()?.fields ?? []).map((rule) => rule.name));
    for (const rule of rules) $(`${rule.name}-field`).hidden = !names.has(rule.name);
  }

  // The first state: the brushes, their fields and the lengths' ranges.
  function setUp(state) {
    brushes = new Map((state.brushes ?? []).map((brush) => [brush.name, brush]));
    rules = [...new Map([...brushes.values()].flatMap((brush) => brush.fields).map((rule) => [rule.name, rule])).values()];
    // Lengths are in the log's units: fractions of the diagonal, or scene units.
    const lengthScale = state.units === 'diagonal' ? 1 : state.diagonal;
    setRange($('radius'), RADIUS.min * lengthScale, RADIUS.max * lengthScale, RADIUS.value * lengthScale);
    const previous = $('brush').value;
    $('brush').replaceChildren(...[...brushes.keys()].map((name) => new Option(name, name)));
    if (brushes.has(previous)) $('brush').value = previous;
    $('brush-fields').replaceChildren(...rules.map((rule) => fieldControl(rule, state, lengthScale)));
    for (const rule of rules) $(rule.name).addEventListener('input', showValues);
    const lengths = ['radius', ...rules.filter(isLength).map((rule) => rule.name)].join(' and ');
    $('units').textContent = state.units === 'diagonal'
      ? `${lengths}: fractions of the scene’s diagonal`
      : `${lengths}: scene units (diagonal ${state.diagonal.toPrecision(4)})`;
    const lights = Math.max(1, state.lights);
    $('light').replaceChildren(...Array.from({ length: lights }, (_, i) => new Option(String(i), String(i))));
    showFields();
    showValues();
  }

  // The stroke-log stroke of the brush: only the fields that apply to it, since the log
  // refuses the others. A length left at 0 is left out (its default, the radius); a number
  // field left empty goes as null (JSON has no NaN), so the server's message names it.
  function strokeFields() {
    const brush = chosen();
    const stroke = { brush: $('brush').value, channel: $('channel').value, light: Number($('light').value), radius: Number($('radius').value) };
    for (const rule of brush?.fields ?? []) {
      const input = $(rule.name);
      if (rule.type === 'boolean') stroke[rule.name] = input.checked;
      else if (!isLength(rule)) stroke[rule.name] = input.valueAsNumber;
      else if (input.valueAsNumber > 0) stroke[rule.name] = input.valueAsNumber;
    }
    const key = $('key').value;
    if (key !== 'time') stroke.key = key;
    if (key === 'expression') stroke.expression = expression();
    return stroke;
  }

  $('brush').addEventListener('change', showFields);
  $('radius').addEventListener('input', showValues);
  showValues();

  return { setUp, strokeFields, radius: () => Number($('radius').value) };
}
