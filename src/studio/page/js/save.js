// The Save tab: the scenario being edited (its file, the overrides, a planned gait: state.js
// runTarget) written into the workspace by POST /api/save as YAML and its trajectory CSV, so that
// `bipedsim run SAVED.yaml` gives the summary the studio's run of it gives. An existing file is
// replaced only when "Replace existing files" is ticked.
import { postJson } from './api.js';
import { showMessage } from './message.js';
import { editing, onEditingChange, runTarget } from './state.js';

let ui = null;

export async function mount(panel) {
  panel.innerHTML = `
<h2>Save</h2>
<div class="card save-card">
  <p id="save-what"></p>
  <label>Save as <input id="save-path" type="text" size="40" value="saved/scenario.yaml"></label>
  <label><input id="save-overwrite" type="checkbox"> Replace existing files</label>
  <button id="save-button">Save</button>
  <p id="save-result" aria-live="polite"></p>
</div>`;
  ui = Object.fromEntries(['what', 'path', 'overwrite', 'button', 'result'].map((k) => [k, panel.querySelector(`#save-${k}`)]));
  ui.button.addEventListener('click', () => save().catch((e) => {
    ui.result.textContent = '';
    showMessage(e.message);
  }));
  onEditingChange(describe);
  describe();
}

export function shown() {
  describe();
}

function describe() {
  if (!ui) return;
  const target = runTarget();
  const sets = Object.entries(target.set).map(([k, v]) => `${k}=${v}`);
  ui.what.textContent = target.scenario
    ? `${target.scenario}${editing.gait ? ' (the planned gait)' : ''}${sets.length ? ` with ${sets.join(', ')}` : ''}`
    : 'No scenario chosen.';
}

async function save() {
  showMessage('');
  const target = runTarget();
  const answer = await postJson('/api/save', { ...target, to: ui.path.value.trim(), overwrite: ui.overwrite.checked });
  ui.result.textContent = `Saved ${answer.scenario}${answer.trajectory ? ` and ${answer.trajectory}` : ''} ` +
    `(${answer.bytes} bytes): bipedsim run ${answer.scenario}`;
  ui.result.dataset.saved = answer.scenario;
}
