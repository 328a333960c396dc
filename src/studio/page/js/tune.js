// The Tune tab: the paper's PID tuning on its three rigs (docs/studio.md, docs/tuning.md). Kp,
// Kd and Ki on log-scale sliders with number boxes, the rig's parameters and requirements; every
// change re-simulates (POST /api/tune/RIG; while one request is in flight only the newest change
// waits) and redraws the step response, the stepinfo table, the requirements (green: met, red:
// not) and, for the servo, the Bode plot of L with its margins. Auto-tune runs the server's
// search as a job (POST /api/tune/RIG/auto) with a progress bar; "Use these gains" puts the
// gains into the scenario being edited (state.js).
import { ApiError, deleteJson, getJson, postJson } from './api.js';
import { lineChart } from './charts.js';
import { showMessage } from './message.js';
import { setOverride } from './state.js';

// Each rig: its paper gains (the CLI's defaults), its parameters and requirements as the API's
// fields (default null: none), the response's series drawn and its stepinfo rows, and the
// scenario keys its gains go to.
const rigs = {
  servo: {
    title: 'servo pendulum (10 kg at 0.4 m, 0.1 rad step)',
    gains: { kp: 241, kd: 110, ki: 55 },
    units: { kp: 'N·m/rad', kd: 'N·m·s/rad', ki: 'N·m/(rad·s)' },
    params: [
      ['mass', 'mass (kg)', 10], ['length', 'length (m)', 0.4], ['step', 'step (rad)', 0.1],
      ['torque_limit', 'torque limit (N·m)', null], ['settling_threshold', 'settling threshold', 0.02],
      ['duration', 'duration (s)', 20], ['dt', 'dt (s)', 1e-3],
    ],
    requirements: [
      ['max_overshoot', 'max overshoot (%)'], ['max_settling', 'max settling (s)'],
      ['max_rise', 'max rise (s)'], ['max_sse', 'max steady-state error (rad)'],
      ['max_torque', 'max torque (N·m)'],
    ],
    series: [['angle_rad', 'angle (rad)'], ['desired_rad', 'desired (rad)']],
    seriesCount: 4,  // columns of the response beside time_s (max_points per pixel)
    yLabel: 'rad',
    rows: [
      ['rise_time_s', 'rise time (s)'], ['settling_time_s', 'settling time (s)'],
      ['overshoot_pct', 'overshoot (%)'], ['undershoot_pct', 'undershoot (%)'],
      ['peak', 'peak (rad)'], ['peak_time_s', 'peak time (s)'],
      ['steady_state_error', 'steady-state error (rad)'], ['final_value', 'final value (rad)'],
      ['peak_torque_Nm', 'peak torque (N·m)'],
    ],
    keys: 'servos.gains',
  },
  ground: {
    title: '35 kg drop onto the ground (0.1 m)',
    gains: { kp: 1.8e6, kd: 3e4, ki: 11e6 },
    units: { kp: 'N/m', kd: 'N·s/m', ki: 'N/(m·s)' },
    params: [
      ['mass', 'mass (kg)', 35], ['drop', 'drop (m)', 0.1],
      ['settling_threshold', 'settling threshold', 0.02], ['duration', 'duration (s)', 1],
      ['dt', 'dt (s)', 1e-4],
    ],
    choices: [['ground_mode', 'ground mode', ['paper', 'no_pull']]],
    requirements: [
      ['max_sink', 'max sink (m)'], ['max_settling', 'max settling (s)'],
    ],
    flags: [['no_bounce', 'no bounce']],
    series: [['height_m', 'height (m)']],
    seriesCount: 3,
    yLabel: 'm',
    rows: [
      ['max_sink_m', 'max sink (m)'], ['settling_time_s', 'settling time (s)'],
      ['touchdown_time_s', 'touchdown (s)'], ['bounces', 'bounces'], ['chatter', 'chatter'],
      ['final_height_m', 'final height (m)'], ['peak_force_N', 'peak force (N)'],
    ],
    keys: 'ground.gains',
  },
  friction: {
    title: '400 N push on the 35 kg block (friction)',
    gains: { kp: 8e4, kd: 5e3, ki: 1e5 },
    units: { kp: 'N/m', kd: 'N·s/m', ki: 'N/(m·s)' },
    params: [
      ['mass', 'mass (kg)', 35], ['force', 'force (N)', 400], ['push_at', 'push at (s)', 0.5],
      ['mu', 'Coulomb mu', null], ['ground_kp', 'ground Kp (N/m)', 1.8e6],
      ['ground_kd', 'ground Kd (N·s/m)', 3e4], ['ground_ki', 'ground Ki (N/(m·s))', 11e6],
      ['settling_threshold', 'settling threshold', 0.02], ['duration', 'duration (s)', 3],
      ['dt', 'dt (s)', 2e-4],
    ],
    requirements: [
      ['max_slide', 'max slide (m)'], ['max_final_slide', 'max final slide (m)'],
      ['max_settling', 'max settling (s)'],
    ],
    series: [['slide_m', 'slide (m)']],
    seriesCount: 4,
    yLabel: 'm',
    rows: [
      ['max_slide_m', 'max slide (m)'], ['final_slide_m', 'final slide (m)'],
      ['settling_time_s', 'settling time (s)'], ['peak_friction_N', 'peak friction (N)'],
    ],
    keys: 'ground.friction.gains',
  },
};
const gainNames = { kp: 'Kp', kd: 'Kd', ki: 'Ki' };
const sliderSteps = 400;  // over 4 decades: 0.01 decade a step
const decades = 2;        // each slider spans the paper's gain x 10^(+-2), auto-tune's box

let panel = null;
let rigName = 'servo';
let stepChart = null, magChart = null, phaseChart = null;
const sending = { busy: false, pending: null };  // the request in flight, the newest change
let job = null;  // the auto-tune job being polled: {id, timer}

const $ = (id) => panel.querySelector(`#${id}`);
const fmt = (v) => (v === null || v === undefined ? '—'
  : typeof v === 'number' ? Number(v.toPrecision(5)).toString() : String(v));
/// A gain rounded to 4 significant digits, as auto-tune prints gains.
const rounded = (v) => Number(v.toPrecision(4));

// Slider position <-> gain: log10 over [paper / 10^decades, paper * 10^decades].
function gainAt(name, position) {
  const base = Math.log10(rigs[rigName].gains[name]);
  return rounded(10 ** (base - decades + (2 * decades * position) / sliderSteps));
}
function positionOf(name, gain) {
  const base = Math.log10(rigs[rigName].gains[name]);
  const p = ((Math.log10(gain) - base + decades) / (2 * decades)) * sliderSteps;
  return Math.round(Math.min(sliderSteps, Math.max(0, Number.isFinite(p) ? p : 0)));
}

function numberField(id, label, value, placeholder = 'none') {
  return `<label for="${id}">${label}</label><input type="number" step="any" id="${id}"
    value="${value ?? ''}" placeholder="${placeholder}">`;
}

function controlsHtml() {
  const rig = rigs[rigName];
  const gains = Object.keys(gainNames).map((g) => `
    <div class="tune-gain">
      <span id="tune-${g}-label" class="tune-gain-name">${gainNames[g]}</span>
      <input type="range" id="tune-${g}-slider" min="0" max="${sliderSteps}" step="1"
        aria-labelledby="tune-${g}-label" aria-describedby="tune-${g}-units">
      <input type="number" step="any" id="tune-${g}" aria-labelledby="tune-${g}-label">
      <span id="tune-${g}-units" class="tune-units">${rig.units[g]}</span>
    </div>`).join('');
  const params = rig.params.map(([k, label, d]) => numberField(`tune-p-${k}`, label, d)).join('');
  const choices = (rig.choices || []).map(([k, label, options]) => `<label for="tune-p-${k}">${label}</label>
    <select id="tune-p-${k}">${options.map((o) => `<option>${o}</option>`).join('')}</select>`).join('');
  const paper = rigName === 'servo' ? 'none' : "paper's";
  const reqs = rig.requirements.map(([k, label]) => numberField(`tune-r-${k}`, label, null, paper)).join('');
  const flags = (rig.flags || []).map(([k, label]) => `<label for="tune-r-${k}">${label}</label>
    <select id="tune-r-${k}"><option value="">${paper}</option><option>true</option>
    <option>false</option></select>`).join('');
  return `<div class="tune-gains">${gains}</div>
    <details open><summary>Rig parameters</summary><div class="tune-fields">${params}${choices}</div></details>
    <details open><summary>Requirements</summary><div class="tune-fields">${reqs}${flags}</div></details>`;
}

function mountRig() {
  $('tune-controls').innerHTML = controlsHtml();
  for (const g of Object.keys(gainNames)) {
    setGain(g, rigs[rigName].gains[g]);
    $(`tune-${g}-slider`).addEventListener('input', (e) => {
      $(`tune-${g}`).value = gainAt(g, Number(e.target.value));
      changed();
    });
    $(`tune-${g}`).addEventListener('input', (e) => {
      if (e.target.value === '') return;
      $(`tune-${g}-slider`).value = positionOf(g, Number(e.target.value));
      changed();
    });
  }
  for (const el of $('tune-controls').querySelectorAll('.tune-fields input, .tune-fields select'))
    el.addEventListener('change', changed);
  $('tune-bode').hidden = rigName !== 'servo';
  makeCharts();
  changed();
}

function setGain(name, value) {
  $(`tune-${name}`).value = value;
  $(`tune-${name}-slider`).value = positionOf(name, value);
}

/// The API's body for what the controls show: the gains, and every field that is not empty.
function requestBody() {
  const body = {};
  for (const g of Object.keys(gainNames)) body[g] = Number($(`tune-${g}`).value);
  for (const el of $('tune-controls').querySelectorAll('.tune-fields input, .tune-fields select')) {
    if (el.value === '') continue;
    const key = el.id.replace(/^tune-[pr]-/, '');
    body[key] = el.tagName === 'SELECT' ? (el.value === 'true' ? true : el.value === 'false' ? false
      : el.value) : Number(el.value);
  }
  const width = stepChart ? stepChart.bbox.width / devicePixelRatio : 600;
  body.max_points = Math.max(4, Math.round(width) * (2 + 2 * rigs[rigName].seriesCount));
  return body;
}

// A change: re-simulate. One request at a time; a change made meanwhile replaces the one
// waiting, so dragging a slider never queues a backlog.
function changed() {
  sending.pending = { rig: rigName, body: requestBody(), at: performance.now() };
  if (!sending.busy) pump();
}

async function pump() {
  sending.busy = true;
  while (sending.pending) {
    const { rig, body, at } = sending.pending;
    sending.pending = null;
    try {
      const result = await postJson(`/api/tune/${rig}`, body);
      if (rig === rigName) await show(result, at);
    } catch (e) {
      if (rig === rigName) showMessage(e.message);
    }
  }
  sending.busy = false;
}

function makeCharts() {
  const rig = rigs[rigName];
  for (const c of [stepChart, magChart, phaseChart]) if (c) c.destroy();
  magChart = phaseChart = null;
  stepChart = lineChart($('tune-step'), {
    title: 'Step response', xLabel: 'time (s)', yLabel: rig.yLabel,
    series: rig.series.map(([, label], i) => ({ label, dash: i ? [6, 4] : undefined })),
  });
  if (rigName === 'servo') {
    const opts = { xLabel: 'ω (rad/s)', logX: true, height: 170, syncKey: 'tune-bode' };
    magChart = lineChart($('tune-mag'), { ...opts, title: 'Bode: |L|', yLabel: 'dB', series: [{ label: '|L| (dB)' }] });
    phaseChart = lineChart($('tune-phase'), { ...opts, title: 'Bode: ∠L', yLabel: 'deg', series: [{ label: '∠L (deg)' }] });
  }
}

// Draws a tune answer; `at` is when the change it answers was made (for the latency shown in
// data-latency-ms once the frame with the new chart is ready).
async function show(result, at) {
  showMessage('');
  const rig = rigs[rigName];
  const r = result.response;
  stepChart.setData([r.time_s, ...rig.series.map(([col]) => r[col])]);
  showTable(result);
  showRequirements(result);
  if (rigName === 'servo') showBode(result);
  await new Promise((done) => requestAnimationFrame(() => done()));
  const step = $('tune-step');
  step.dataset.redraws = String(Number(step.dataset.redraws || 0) + 1);
  step.dataset.kp = String(result.gains.kp);
  step.dataset.latencyMs = (performance.now() - at).toFixed(1);
}

function showTable(result) {
  const rows = rigs[rigName].rows.map(([key, label]) =>
    `<tr><th scope="row">${label}</th><td class="num" id="tune-value-${key}">${fmt(result[key])}</td></tr>`);
  const settled = 'settled' in result ? `<tr><th scope="row">settled</th><td class="num" id="tune-value-settled">${result.settled}</td></tr>` : '';
  $('tune-table').innerHTML = `<table aria-label="Step response metrics"><thead><tr><th scope="col">metric (unit)</th>
    <th scope="col" class="num">value</th></tr></thead><tbody>${rows.join('')}${settled}
    <tr><th scope="row">completed</th><td class="num" id="tune-value-completed">${result.completed}</td></tr></tbody></table>`;
}

function showRequirements(result) {
  const list = $('tune-requirements');
  if (!result.requirements.length) {
    list.innerHTML = '<li class="tune-none">no requirement given</li>';
    return;
  }
  list.innerHTML = result.requirements.map((q) => `<li class="${q.pass ? 'pass' : 'fail'}" data-pass="${q.pass}">
    ${q.pass ? '✔' : '✘'} ${q.name}: ${fmt(q.value)} (limit ${fmt(q.limit)}) ${q.pass ? 'met' : 'missed'}</li>`).join('');
}

function showBode(result) {
  const b = result.bode;
  magChart.setData([b.omega_rad_s, b.L_mag_db]);
  phaseChart.setData([b.omega_rad_s, b.L_phase_deg]);
  const m = result.frequency_response.margins;
  $('tune-gain-margin').textContent = m.gain_margin_db === null ? `∞ (${m.gain_margin_note || 'no phase crossover'})`
    : `${fmt(m.gain_margin_db)} dB at ${fmt(m.phase_crossover_rad_s)} rad/s`;
  $('tune-phase-margin').textContent = m.phase_margin_deg === null ? '∞ (no gain crossover)'
    : `${fmt(m.phase_margin_deg)}° at ${fmt(m.gain_crossover_rad_s)} rad/s`;
}

// Auto-tune: a job on the server, polled while it runs; its progress is the search's
// simulations done over their most.
async function autoTune() {
  if (job) return;
  const body = requestBody();
  body.max_evals = Number($('tune-max-evals').value);
  const rig = rigName;
  try {
    const { id } = await postJson(`/api/tune/${rig}/auto`, body);
    job = { id, rig };
    showJob('queued', 0);
    poll();
  } catch (e) {
    showMessage(e.message);
  }
}

async function poll() {
  if (!job) return;
  try {
    const s = await getJson(`/api/tune/jobs/${job.id}`);
    showJob(s.state, s.progress);
    if (s.state === 'done' || s.state === 'failed') {
      const finished = job;
      job = null;
      endJob();
      if (s.state === 'failed') showMessage(s.error);
      else if (finished.rig === rigName) useResult(s.result);
      return;
    }
  } catch (e) {
    job = null;
    endJob();
    showMessage(e instanceof ApiError ? e.message : String(e));
    return;
  }
  job.timer = setTimeout(poll, 150);
}

function useResult(result) {
  for (const g of Object.keys(gainNames)) setGain(g, result.gains[g]);
  show(result, performance.now());
  showMessage(result.auto ? result.auto.message : 'auto-tune done', 'info');
}

function showJob(state, progress) {
  $('tune-auto-status').hidden = false;
  $('tune-progress').value = progress;
  $('tune-progress-text').textContent = `${state}: ${Math.round(100 * progress)} %`;
  $('tune-auto').disabled = true;
  $('tune-cancel').disabled = false;
}

function endJob() {
  $('tune-auto').disabled = false;
  $('tune-cancel').disabled = true;
}

async function cancelJob() {
  if (!job) return;
  clearTimeout(job.timer);
  const { id } = job;
  job = null;
  endJob();
  $('tune-progress-text').textContent = 'cancelled';
  try { await deleteJson(`/api/tune/jobs/${id}`); } catch (e) { showMessage(e.message); }
}

function useGains() {
  const keys = rigs[rigName].keys;
  for (const g of Object.keys(gainNames)) setOverride(`${keys}.${g}`, Number($(`tune-${g}`).value));
  showMessage(`the scenario being edited now has ${keys}: kp ${$('tune-kp').value}, kd ${
    $('tune-kd').value}, ki ${$('tune-ki').value}`, 'info');
}

export async function mount(root) {
  panel = root;
  panel.innerHTML = `<h2>Tune</h2>
  <div class="row tune">
    <div class="card tune-side">
      <label for="tune-rig">rig</label>
      <select id="tune-rig">${Object.entries(rigs).map(([k, r]) => `<option value="${k}">${k}: ${r.title}</option>`).join('')}</select>
      <div id="tune-controls"></div>
      <div class="tune-actions">
        <label for="tune-max-evals">max evaluations</label>
        <input type="number" id="tune-max-evals" min="1" max="1000" step="1" value="150">
        <button id="tune-auto" type="button">Auto-tune</button>
        <button id="tune-cancel" type="button" disabled>Cancel auto-tune</button>
        <div id="tune-auto-status" hidden>
          <label for="tune-progress">auto-tune progress</label>
          <progress id="tune-progress" max="1" value="0"></progress>
          <span id="tune-progress-text" aria-live="polite"></span>
        </div>
        <button id="tune-use" type="button">Use these gains</button>
      </div>
    </div>
    <div class="tune-main">
      <div class="card" id="tune-step" data-redraws="0"></div>
      <div class="row">
        <div class="card" id="tune-table"></div>
        <div class="card"><h3>Requirements</h3><ul id="tune-requirements" class="tune-requirements"></ul></div>
      </div>
      <div class="card" id="tune-bode">
        <div id="tune-mag"></div><div id="tune-phase"></div>
        <dl class="tune-margins"><dt>gain margin</dt><dd id="tune-gain-margin">—</dd>
        <dt>phase margin</dt><dd id="tune-phase-margin">—</dd></dl>
      </div>
    </div>
  </div>`;
  $('tune-rig').addEventListener('change', (e) => {
    rigName = e.target.value;
    mountRig();
  });
  $('tune-auto').addEventListener('click', autoTune);
  $('tune-cancel').addEventListener('click', cancelJob);
  $('tune-use').addEventListener('click', useGains);
  mountRig();
}
