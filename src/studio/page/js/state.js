// What the page is editing, shared by the tabs: the scenario file in the workspace it started
// from and the overrides on it, each one `--set key=value` as `bipedsim run` takes it (the Tune
// tab's "Use these gains" sets the servo gains, the Walk tab the gait, the Robot tab the model
// file). A run is POST /api/runs {scenario, set}; Save writes the same pair out as files.

const listeners = new Set();

export const editing = {
  scenarioPath: '',  // workspace-relative, '' before one is chosen
  set: {},           // key -> value (string, number or boolean), as the API's "set"
  runs: [],          // [{id, label}] the runs this page started or opened, oldest first: the
                     // Compare tab's choices (its default: the last two)
  gait: null,        // the walk the Walk tab planned (POST /api/gait's answer), run instead of the
                     // scenario's own trajectory; null: the scenario's trajectory
};

function changed(what) {
  for (const listener of listeners) listener(what);
}

/// fn(what) after every change; what is 'scenario', 'set' or 'run'.
export function onEditingChange(fn) {
  listeners.add(fn);
  return () => listeners.delete(fn);
}

export function chooseScenario(path) {
  editing.scenarioPath = path;
  editing.set = {};
  changed('scenario');
}

/// Sets (or with value undefined removes) one override.
export function setOverride(key, value) {
  if (value === undefined) delete editing.set[key];
  else editing.set[key] = value;
  changed('set');
}

/// A run the page started (POST /api/runs) or opened; label says what it was (scenario, changes).
export function recordRun(id, label) {
  editing.runs.push({ id, label });
  changed('run');
}

/// Runs the walk planned by POST /api/gait (its answer), or with null the scenario's own trajectory.
export function setPlannedGait(gait) {
  editing.gait = gait;
  changed('gait');
}

/// What a run or a save of the scenario being edited sends: {scenario, set}. With a planned gait,
/// its scenario (which names the model already: a 'model' override, relative to the edited
/// scenario's folder, was applied when it was planned).
export function runTarget() {
  if (!editing.gait) return { scenario: editing.scenarioPath, set: { ...editing.set } };
  const set = { ...editing.set };
  delete set.model;
  return { scenario: editing.gait.scenario, set };
}
