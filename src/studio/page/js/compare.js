// The Compare tab: two runs (before and after a change of gains, gait or model), chosen among
// the runs this page started or opened, overlaid on the same charts (the run before in greys) — one joint's measured and
// desired angle and its torque, the feet's friction forces, the centre of mass — beside a table
// of their summaries' figures and the change between them.
import { getJson, withQuery } from './api.js';
import { lineChart, uPlot } from './charts.js';
import { showMessage } from './message.js';
import { editing, onEditingChange } from './state.js';

const kMaxPoints = 1200;  // per run and chart: a chart's width in pixels, about
let panel = null;
let charts = [];

export async function mount(root) {
  panel = root;
  panel.innerHTML = `
    <h2>Compare two runs</h2>
    <div class="row compare-choice">
      <label>Before <select id="compare-before" aria-label="Run before the change"></select></label>
      <label>After <select id="compare-after" aria-label="Run after the change"></select></label>
      <label>Joint <select id="compare-joint" aria-label="Joint to compare"></select></label>
      <button id="compare-show" type="button">Compare</button>
    </div>
    <p id="compare-empty" class="muted">Run something twice (the Walk tab, or open run folders) to
      compare: the runs this page started or opened are listed here.</p>
    <div class="row">
      <div class="card"><table id="compare-table" aria-label="The two runs' figures"></table></div>
      <div id="compare-charts"></div>
    </div>`;
  for (const [id, event] of [['#compare-show', 'click'], ['#compare-joint', 'change']])
    panel.querySelector(id).addEventListener(event, () => compare().catch((e) => showMessage(e.message)));
  onEditingChange((what) => { if (what === 'run') listRuns(); });
  listRuns();
}

export function shown() {
  listRuns();
}

function listRuns() {
  if (!panel) return;
  const before = panel.querySelector('#compare-before');
  const after = panel.querySelector('#compare-after');
  const keep = [before.value, after.value];
  for (const select of [before, after]) {
    select.innerHTML = '';
    for (const run of editing.runs) select.add(new Option(`${run.label} (${run.id.slice(0, 6)})`, run.id));
  }
  const n = editing.runs.length;
  before.value = keep[0] || (n >= 2 ? editing.runs[n - 2].id : n ? editing.runs[0].id : '');
  after.value = keep[1] || (n ? editing.runs[n - 1].id : '');
  panel.querySelector('#compare-empty').hidden = n >= 2;
}

async function compare() {
  const ids = [panel.querySelector('#compare-before').value, panel.querySelector('#compare-after').value];
  if (!ids[0] || !ids[1]) throw new Error('choose two runs to compare');
  const summaries = await Promise.all(ids.map((id) => getJson(`/api/runs/${id}/summary`)));
  const joints = Object.keys(summaries[0].joints || {});
  const jointSelect = panel.querySelector('#compare-joint');
  if (![...jointSelect.options].some((o) => o.value === jointSelect.value) || jointSelect.options.length !== joints.length) {
    const keep = jointSelect.value;
    jointSelect.innerHTML = '';
    for (const j of joints) jointSelect.add(new Option(j, j));
    jointSelect.value = joints.includes(keep) ? keep : (joints.find((j) => j.startsWith('ankle')) || joints[0] || '');
  }
  drawTable(summaries);
  await drawCharts(ids, summaries, jointSelect.value);
  showMessage('');
}

// Figures of summary.json worth comparing: [label, unit, value of a summary].
function figures(summaries) {
  const rows = [
    ['completed', '', (s) => s.completed],
    ['fell', '', (s) => s.fell],
    ['simulated', 's', (s) => s.simulated_s],
    ['walk steps', '', (s) => s.walk && s.walk.steps],
    ['walk distance', 'm', (s) => s.walk && s.walk.distance_m],
    ['walk mean speed', 'm/s', (s) => s.walk && s.walk.mean_speed_mps],
    ['walk ankle peak torque', 'N·m', (s) => s.walk && s.walk.ankle_peak_torque_Nm],
  ];
  for (const j of Object.keys(summaries[0].joints || {})) {
    rows.push([`${j} peak |torque|`, 'N·m', (s) => s.joints[j] && s.joints[j].torque_peak_abs_Nm]);
    rows.push([`${j} tracking rms`, 'rad', (s) => s.joints[j] && s.joints[j].tracking_rms_rad]);
  }
  for (const f of Object.keys(summaries[0].feet || {})) {
    rows.push([`${f} max penetration`, 'm', (s) => s.feet[f] && s.feet[f].max_penetration_m]);
    rows.push([`${f} max slide`, 'm', (s) => s.feet[f] && s.feet[f].max_slide_m]);
  }
  return rows;
}

function cell(value) {
  if (value === undefined || value === null) return '—';
  if (typeof value === 'number') return Number.isInteger(value) ? String(value) : value.toPrecision(4);
  return String(value);
}

function drawTable(summaries) {
  const table = panel.querySelector('#compare-table');
  const rows = figures(summaries).filter(([, , get]) => summaries.some((s) => get(s) !== undefined));
  table.innerHTML = '<thead><tr><th scope="col">figure</th><th scope="col" class="num">before</th>' +
    '<th scope="col" class="num">after</th><th scope="col" class="num">change</th></tr></thead>';
  const body = table.createTBody();
  for (const [label, unit, get] of rows) {
    const [a, b] = summaries.map(get);
    const change = typeof a === 'number' && typeof b === 'number'
      ? (a !== 0 ? `${(100 * (b - a) / Math.abs(a)).toFixed(1)} %` : cell(b - a)) : (a === b ? '' : 'changed');
    const tr = body.insertRow();
    tr.dataset.figure = label;
    tr.innerHTML = `<th scope="row">${label}${unit ? ` (${unit})` : ''}</th><td class="num">${cell(a)}</td>` +
      `<td class="num">${cell(b)}</td><td class="num">${change}</td>`;
  }
}

// One chart a quantity, both runs' samples on the union of their times (uPlot.join).
async function drawCharts(ids, summaries, joint) {
  const feet = Object.keys(summaries[0].feet || {});
  const plots = [
    { title: `${joint}: measured and desired angle`, yLabel: 'rad',
      columns: [joint, `${joint}_desired_rad`], names: ['angle', 'desired'] },
    { title: `${joint}: torque`, yLabel: 'N·m', columns: [`${joint}_torque_Nm`], names: ['torque'] },
    { title: 'Friction force per foot', yLabel: 'N', columns: feet.map((f) => `${f}_fx_N`), names: feet },
    { title: 'Centre of mass, forward', yLabel: 'm', columns: ['com_x_m'], names: ['CoM x'] },
  ];
  const available = await Promise.all(ids.map((id) => getJson(`/api/runs/${id}/columns`)));
  for (const chart of charts) chart.destroy();
  charts = [];
  const holder = panel.querySelector('#compare-charts');
  holder.innerHTML = '';
  for (const plot of plots) {
    const columns = plot.columns.filter((c) => available.every((a) => a.columns.includes(c)));
    if (!columns.length) continue;
    const logs = await Promise.all(ids.map((id) => getJson(withQuery(`/api/runs/${id}/log`,
      { columns: ['time_s', ...columns].join(','), max_points: kMaxPoints }))));
    const div = document.createElement('div');
    div.className = 'compare-chart';
    holder.appendChild(div);
    const series = [];
    for (const [r, run] of ['before', 'after'].entries())
      for (const c of columns)
        series.push({ label: `${plot.names[plot.columns.indexOf(c)]} ${run}`, spanGaps: true,
          stroke: r === 0 ? ['#8c959f', '#c4c9cf'][columns.indexOf(c) % 2] : undefined, dash: c.endsWith('_desired_rad') ? [6, 4] : undefined });
    const chart = lineChart(div, { title: plot.title, xLabel: 'time (s)', yLabel: plot.yLabel,
      series, syncKey: 'compare' });
    const tables = logs.map((log) => [log.time_s, ...columns.map((c) => log[c])]);
    chart.setData(uPlot.join(tables));
    div.dataset.points = String(tables[0][0].length + tables[1][0].length);
    charts.push(chart);
  }
}
