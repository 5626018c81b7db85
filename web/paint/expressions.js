// The expression panel: the scene's morph targets (state.expressions: names, or
// indices for unnamed targets) and a weight slider that follows the shown frame's
// weight of the chosen one; letting go of the slider keys that weight at this
// frame (onWeight(expression, weight), a set-expression). With no morph targets it
// says so, and the stroke's "expression" key is off.
//
// createExpressionPanel(page, { onWeight }).

export function createExpressionPanel(page, { onWeight }) {
  const { $ } = page;
  // While the slider is held, the frames shown do not move it.
  let dragging = false;

  // The expression chosen: a name, or an index for unnamed targets.
  function value() {
    const option = $('expression').selectedOptions[0];
    if (!option) return null;
    return option.dataset.index !== undefined ? Number(option.dataset.index) : option.value;
  }

  function show() {
    const names = page.state.expressions ?? [];
    $('no-expressions').hidden = names.length > 0;
    $('expression-field').hidden = names.length === 0;
    $('weight-field').hidden = names.length === 0;
    const keyOption = [...$('key').options].find((o) => o.value === 'expression');
    keyOption.disabled = names.length === 0;
    const chosen = $('expression').value;
    $('expression').replaceChildren(...names.map((name) => {
      const option = new Option(typeof name === 'number' ? `target ${name}` : name, String(name));
      if (typeof name === 'number') option.dataset.index = String(name);
      return option;
    }));
    if (names.map(String).includes(chosen)) $('expression').value = chosen;
  }

  // The slider follows the shown frame's weight of the chosen expression (its log track).
  function showWeight() {
    if (dragging) return;
    const weight = page.lastFrame?.expression_weights?.[String(value())];
    $('weight').value = String(weight ?? 0);
    $('weight-value').textContent = weight === undefined ? 'animation' : Number(weight).toFixed(2);
  }

  $('expression').addEventListener('change', showWeight);
  $('weight').addEventListener('input', () => {
    dragging = true;
    $('weight-value').textContent = Number($('weight').value).toFixed(2);
  });
  $('weight').addEventListener('change', () => {
    dragging = false;
    const expression = value();
    if (expression === null) return;
    onWeight(expression, Number($('weight').value));
  });

  return { show, showWeight, value };
}
