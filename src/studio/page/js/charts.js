// Line charts with uPlot (npm's copy, served from /page/vendor): one x axis (time, or frequency
// on a log scale), any number of series. Charts made with the same `syncKey` share uPlot's
// hover cursor; `timeMarker` draws a vertical line at the time the page is showing (the Walk
// tab's animation), so every chart and the robot say the same instant.
import uPlot from '/page/vendor/uPlot.esm.js';

export { uPlot };

const palette = ['#1f6feb', '#cf222e', '#1a7f37', '#8250df', '#bf8700', '#0a7ea4', '#57606a'];

/// A chart in `container`: opts {title, xLabel, yLabel, series: [{label, stroke?, dash?,
/// spanGaps?}] (spanGaps: draw across nulls, as in uPlot.join's result of two runs' samples),
/// logX?, width?, height?, syncKey?, timeMarker?: () => t_s or null}. Returns the uPlot; give
/// it data with chart.setData([x, y1, y2, ...]).
export function lineChart(container, opts) {
  const plugins = opts.timeMarker ? [timeMarkerPlugin(opts.timeMarker)] : [];
  const options = {
    title: opts.title,
    width: opts.width || Math.max(320, Math.min(container.clientWidth || 560, 720)),
    height: opts.height || 220,
    scales: { x: opts.logX ? { time: false, distr: 3 } : { time: false } },
    axes: [{ label: opts.xLabel }, { label: opts.yLabel }],
    series: [{ label: opts.xLabel }].concat(opts.series.map((s, i) => ({
      label: s.label,
      stroke: s.stroke || palette[i % palette.length],
      width: 1.5,
      dash: s.dash,
      spanGaps: Boolean(s.spanGaps),
      points: { show: false },
    }))),
    cursor: opts.syncKey ? { sync: { key: opts.syncKey } } : {},
    legend: { live: true },
    plugins,
  };
  const data = [[]].concat(opts.series.map(() => []));
  return new uPlot(options, data, container);
}

function timeMarkerPlugin(timeOf) {
  return {
    hooks: {
      draw: [(u) => {
        const t = timeOf();
        if (t === null || t === undefined || !Number.isFinite(t)) return;
        const x = u.valToPos(t, 'x', true);
        const { top, height, left, width } = u.bbox;
        if (x < left || x > left + width) return;
        const ctx = u.ctx;
        ctx.save();
        ctx.strokeStyle = '#bf8700';
        ctx.lineWidth = 2 * devicePixelRatio;
        ctx.beginPath();
        ctx.moveTo(x, top);
        ctx.lineTo(x, top + height);
        ctx.stroke();
        ctx.restore();
      }],
    },
  };
}

/// Redraws a chart's overlay (its time marker) without new data.
export function redrawMarker(chart) {
  chart.redraw(false, false);
}
