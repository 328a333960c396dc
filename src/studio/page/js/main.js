// The page: five tabs (Tune, Robot, Walk, Compare, Save), each a module with mount(panel), and
// the message line every tab reports errors in (message.js).
import { getJson } from './api.js';
import { showMessage } from './message.js';
import { chooseScenario, editing, onEditingChange } from './state.js';

const tabs = ['tune', 'robot', 'walk', 'compare', 'save'];
const mounted = new Map();

async function select(name) {
  for (const tab of tabs) {
    const on = tab === name;
    document.getElementById(`tab-${tab}`).setAttribute('aria-selected', String(on));
    document.getElementById(`panel-${tab}`).hidden = !on;
  }
  if (!mounted.has(name)) {
    const module = await import(`./${name}.js`);
    mounted.set(name, module);
    await module.mount(document.getElementById(`panel-${name}`));
  } else if (mounted.get(name).shown) {
    mounted.get(name).shown();
  }
}

function showEditing() {
  const overrides = Object.keys(editing.set).length;
  document.getElementById('editing').textContent = editing.scenarioPath
    ? `editing ${editing.scenarioPath}${overrides ? ` (${overrides} change${overrides > 1 ? 's' : ''})` : ''}`
    : 'no scenario chosen';
}

async function start() {
  let first = 'tune';
  onEditingChange(showEditing);
  for (const tab of tabs)
    document.getElementById(`tab-${tab}`).addEventListener('click', () =>
      select(tab).catch((e) => showMessage(e.message)));
  try {
    const session = await getJson('/api/session');
    document.title = `bipedsim studio ${session.version}`;
    // A run folder opens in the Walk tab (walk.js opens the run); a scenario is edited.
    if (session.initial_kind === 'run') first = 'walk';
    else if (session.initial_path) chooseScenario(session.initial_path);
  } catch (e) {
    showMessage(e.message);
  }
  showEditing();
  await select(first);
}

start().catch((e) => showMessage(e.message));
