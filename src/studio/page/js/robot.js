// The Robot tab: a model file (the scenario being edited's model by default) drawn standing
// (GET /api/model's "standing": the report's geometry) beside its bodies and joints in a table
// whose numbers are editable. Every change is checked on the server by the model file's own
// loader (POST /api/model/check with all the edits made so far; one request at a time, the newest
// change waiting, as the Tune tab sends), then the robot, the total mass and the plausibility
// warnings are redrawn; a refusal is shown at its cell (class field-error, the library's message
// beside it and in the message line). "Save as" writes the edited model (POST /api/model/save)
// and sets the scenario's `model` override to it.
import { ApiError, getJson, postJson } from './api.js';
import { showMessage } from './message.js';
import { drawFrame, fitView, frameHeight } from './robot_canvas.js';
import { editing, onEditingChange, setOverride } from './state.js';

// The editable numbers: [field (the API's), column title, what the screen reader says, unit].
const BODY_FIELDS = [
  ['mass_kg', 'mass (kg)', 'mass', 'kg'], ['com_x_m', 'CoM x (m)', 'centre of mass x', 'm'],
  ['com_z_m', 'CoM z (m)', 'centre of mass z', 'm'], ['inertia_kgm2', 'inertia (kg·m²)', 'inertia', 'kg·m²'],
];
const JOINT_FIELDS = [['lower_rad', 'lower limit', 'rad'], ['upper_rad', 'upper limit', 'rad']];

let ui = null;
let source = null;       // what the model is: {path} or {scenario, set}
let model = null;        // the last answer that loaded (GET /api/model's form)
const edits = new Map(); // `${kind}:${name}:${field}` -> {kind, name, field, value}
const sending = { busy: false, pending: null };

const escapeHtml = (s) => String(s).replace(/[&<>"']/g, (c) => `&#${c.charCodeAt(0)};`);
const fmt = (v) => (v === null || v === undefined ? '—' : Number(Number(v).toPrecision(6)).toString());

export async function mount(panel) {
  panel.innerHTML = `<h2>Robot</h2>
<div class="row robot-source card">
  <label>Model file <input id="robot-path" type="text" list="robot-models" size="36"></label>
  <datalist id="robot-models"></datalist>
  <button id="robot-load" type="button">Load</button>
  <button id="robot-scenario-model" type="button">The scenario's model</button>
  <span id="robot-state" aria-live="polite"></span>
</div>
<div class="row">
  <div class="card robot-view">
    <canvas id="robot-canvas" width="420" height="460" aria-label="The robot standing"></canvas>
    <p>Total mass: <output id="robot-total-mass">—</output></p>
    <h3>Plausibility warnings</h3><ul id="robot-warnings" class="robot-warnings"></ul>
    <div class="robot-save">
      <label>New model file <input id="robot-save-to" type="text" size="28"></label>
      <label><input id="robot-overwrite" type="checkbox"> overwrite</label>
      <button id="robot-save" type="button">Save as</button>
    </div>
  </div>
  <div class="robot-tables">
    <div class="card" id="robot-bodies"></div>
    <div class="card" id="robot-joints"></div>
  </div>
</div>`;
  ui = Object.fromEntries(['path', 'models', 'load', 'scenario-model', 'state', 'canvas', 'total-mass',
    'warnings', 'save-to', 'overwrite', 'save', 'bodies', 'joints']
    .map((k) => [k.replace(/-(\w)/g, (_, c) => c.toUpperCase()), panel.querySelector(`#robot-${k}`)]));
  ui.load.addEventListener('click', () => open({ path: ui.path.value.trim() }));
  ui.scenarioModel.addEventListener('click', () => open(scenarioSource()));
  ui.save.addEventListener('click', () => save().catch((e) => showMessage(e.message)));
  onEditingChange((what) => { if (what === 'scenario') open(scenarioSource()); });
  await open(scenarioSource());
}

function scenarioSource() {
  return editing.scenarioPath ? { scenario: editing.scenarioPath, set: { ...editing.set } } : null;
}

// Loads a model afresh (no edits): the table is built from it.
async function open(from) {
  edits.clear();
  if (!from) {
    ui.state.textContent = 'no scenario chosen: name a model file';
    return;
  }
  try {
    model = await postJson('/api/model/check', { ...from, edits: [] });
  } catch (e) {
    showMessage(e.message);
    return;
  }
  source = { path: model.path };
  ui.path.value = model.path;
  ui.saveTo.value = model.path.replace(/(\.ya?ml)$/, '_edited$1');
  ui.state.textContent = `${model.name}: ${model.bodies.length} bodies, ${model.joints.length} joints`;
  showMessage('');
  buildTables();
  show(model);
  listModels(model.path);
}

// The models beside this one, offered in the path box.
async function listModels(path) {
  const folder = path.includes('/') ? path.slice(0, path.lastIndexOf('/')) : '.';
  try {
    const list = await getJson(`/api/files?path=${encodeURIComponent(folder)}`);
    ui.models.innerHTML = list.entries.filter((e) => e.kind === 'model')
      .map((e) => `<option value="${escapeHtml(folder === '.' ? e.name : `${folder}/${e.name}`)}">`).join('');
  } catch (e) { /* the list is a convenience; the box takes any path */ }
}

// A body's length as its shape shows it: a segment's ends apart, a box's longer side, a
// circle's diameter.
function lengthOf(shape) {
  if (!shape) return null;
  if (shape.kind === 'segment') return Math.hypot(shape.to_m[0] - shape.from_m[0], shape.to_m[1] - shape.from_m[1]);
  if (shape.kind === 'box') return Math.max(shape.size_m[0], shape.size_m[1]);
  return 2 * shape.radius_m;
}

function cell(kind, name, field, value, label) {
  const id = `robot-${kind}-${name}-${field}`.replace(/[^\w-]/g, '_');
  return `<td class="num"><input type="text" inputmode="decimal" id="${id}" value="${escapeHtml(fmt(value))}"
    data-kind="${kind}" data-name="${escapeHtml(name)}" data-field="${field}"
    aria-label="${escapeHtml(label)}" aria-describedby="${id}-msg"><span class="field-message" id="${id}-msg"></span></td>`;
}

function buildTables() {
  const bodyRows = model.bodies.map((b) => {
    const values = { mass_kg: b.mass_kg, com_x_m: b.com_m[0], com_z_m: b.com_m[1], inertia_kgm2: b.inertia_kgm2 };
    const cells = BODY_FIELDS.map(([f, , spoken, unit]) => cell('body', b.name, f, values[f], `${spoken} of ${b.name} (${unit})`));
    cells.splice(1, 0, `<td class="num" title="from the shape">${fmt(lengthOf(b.shape))}</td>`);
    return `<tr><th scope="row">${escapeHtml(b.name)}</th>${cells.join('')}</tr>`;
  });
  ui.bodies.innerHTML = `<table aria-label="Bodies"><thead><tr><th scope="col">body</th>
    <th scope="col" class="num">${BODY_FIELDS[0][1]}</th><th scope="col" class="num">length (m)</th>
    ${BODY_FIELDS.slice(1).map(([, title]) => `<th scope="col" class="num">${title}</th>`).join('')}</tr></thead>
    <tbody>${bodyRows.join('')}</tbody></table>`;
  const jointRows = model.joints.map((j) => {
    const limits = j.limits_rad
      ? JOINT_FIELDS.map(([f, spoken, unit], i) => cell('joint', j.name, f, j.limits_rad[i], `${spoken} of ${j.name} (${unit})`)).join('')
      : '<td class="num">—</td><td class="num">—</td>';
    return `<tr><th scope="row">${escapeHtml(j.name)}</th><td>${j.type}</td><td>${escapeHtml(j.parent)}</td>
      <td>${escapeHtml(j.child)}</td>${limits}<td>${j.actuated ? 'yes' : 'no'}</td></tr>`;
  });
  ui.joints.innerHTML = `<table aria-label="Joints"><thead><tr><th scope="col">joint</th><th scope="col">type</th>
    <th scope="col">parent</th><th scope="col">child</th><th scope="col" class="num">lower limit (rad)</th>
    <th scope="col" class="num">upper limit (rad)</th><th scope="col">actuated</th></tr></thead>
    <tbody>${jointRows.join('')}</tbody></table>`;
  for (const input of [...ui.bodies.querySelectorAll('input'), ...ui.joints.querySelectorAll('input')])
    input.addEventListener('input', () => edited(input));
}

// A cell changed: its edit (a number when the text is one, else the text, which the loader
// refuses in its own words) joins the others and they are checked together.
function edited(input) {
  const { kind, name, field } = input.dataset;
  const text = input.value.trim();
  const value = text !== '' && Number.isFinite(Number(text)) ? Number(text) : text;
  edits.set(`${kind}:${name}:${field}`, { [kind]: name, field, value });
  sending.pending = { edits: [...edits.values()], path: source.path };
  if (!sending.busy) pump();
}

async function pump() {
  sending.busy = true;
  while (sending.pending) {
    const { edits: sent, path } = sending.pending;
    sending.pending = null;
    try {
      const answer = await postJson('/api/model/check', { path, edits: sent });
      if (path === source.path && !sending.pending) {
        model = answer;
        showMessage('');
        show(answer);
      }
    } catch (e) {
      if (path === source.path && !sending.pending) refused(e);
    }
  }
  sending.busy = false;
}

function clearErrors() {
  for (const input of ui.bodies.parentElement.querySelectorAll('.field-error')) {
    input.classList.remove('field-error');
    input.removeAttribute('aria-invalid');
  }
  for (const span of ui.bodies.parentElement.querySelectorAll('.field-message')) span.textContent = '';
}

// A refusal: the library's message in the message line and at the cell it names.
function refused(e) {
  clearErrors();
  showMessage(e.message);
  const field = e instanceof ApiError && e.body ? e.body.field : null;
  if (!field) return;
  const kind = field.body !== undefined ? 'body' : 'joint';
  const input = [...ui.bodies.parentElement.querySelectorAll('input[data-field]')].find((i) =>
    i.dataset.kind === kind && i.dataset.name === field[kind] && i.dataset.field === field.field);
  if (!input) return;
  input.classList.add('field-error');
  input.setAttribute('aria-invalid', 'true');
  document.getElementById(`${input.id}-msg`).textContent = e.message;
}

// Draws an answer that loaded: the robot standing, its total mass, the warnings.
function show(answer) {
  clearErrors();
  const { layout, frame } = answer.standing;
  const view = fitView(ui.canvas, frame.com[0], frameHeight(frame));
  drawFrame(ui.canvas, layout, frame, { view, forces: false, text: answer.name });
  ui.totalMass.textContent = `${fmt(answer.total_mass_kg)} kg`;
  ui.totalMass.dataset.kg = String(answer.total_mass_kg);
  ui.warnings.innerHTML = answer.warnings.length
    ? answer.warnings.map((w) => `<li>${escapeHtml(w)}</li>`).join('') : '<li class="robot-none">none</li>';
  ui.canvas.dataset.draws = String(Number(ui.canvas.dataset.draws || 0) + 1);
}

// `target` (workspace-relative) as seen from the folder `dir` (workspace-relative, '' the root):
// how a scenario's model: names it.
function relativePath(dir, target) {
  const from = dir ? dir.split('/') : [], to = target.split('/');
  let common = 0;
  while (common < from.length && common < to.length - 1 && from[common] === to[common]) ++common;
  return [...from.slice(common).map(() => '..'), ...to.slice(common)].join('/');
}

async function save() {
  const answer = await postJson('/api/model/save', {
    path: source.path, edits: [...edits.values()], to: ui.saveTo.value.trim(), overwrite: ui.overwrite.checked,
  });
  if (editing.scenarioPath) {
    const dir = editing.scenarioPath.includes('/') ? editing.scenarioPath.slice(0, editing.scenarioPath.lastIndexOf('/')) : '';
    setOverride('model', relativePath(dir, answer.path));
  }
  await open({ path: answer.path });
  showMessage(`saved ${answer.path} (${answer.edits} change${answer.edits === 1 ? '' : 's'})${
    editing.scenarioPath ? `; the scenario being edited now uses it (model: ${editing.set.model})` : ''}`, 'info');
}
