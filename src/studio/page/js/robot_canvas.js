// The robot on a <canvas>, from the server's scene geometry (GET /api/runs/ID/frames, GET
// /api/model's "standing"): world metres placed by the report's own kinematics
// (report/scene_geometry.hpp), so the page only scales and paints. Colours as the report's
// pictures (robot_drawing.cpp): left limbs light and behind, right limbs dark and in front.

const fills = { left: '#9ec2ed', centre: '#9e9ea3', right: '#2b61b8' };
const edge = '#1a1f2e';

/// A view that shows the robot whole: {centerX_m, groundY_px, pxPerM}, as fit_view does.
export function fitView(canvas, centerX_m, robotHeight_m) {
  const h = canvas.height;
  return { centerX_m, groundY_px: 0.82 * h, pxPerM: (0.82 * h) / (1.3 * Math.max(0.5, robotHeight_m)) };
}

/// The height of a frame's drawing above the ground (for fitView), metres.
export function frameHeight(frame) {
  let top = 0;
  for (const xz of frame.bodies) for (let i = 1; i < xz.length; i += 2) top = Math.max(top, xz[i]);
  return top;
}

/// Paints `frame` (one entry of frames[]) of `layout` (the response's layout) into `canvas`.
/// opts: {view, groundZ_m (default 0), forces (default true), text}.
export function drawFrame(canvas, layout, frame, opts) {
  const ctx = canvas.getContext('2d');
  const v = opts.view;
  const groundZ = opts.groundZ_m || 0;
  const X = (x) => 0.5 * canvas.width + (x - v.centerX_m) * v.pxPerM;
  const Y = (z) => v.groundY_px - (z - groundZ) * v.pxPerM;
  ctx.fillStyle = '#f7f7fa';
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  drawGround(ctx, canvas, v, X);
  for (const side of ['left', 'centre', 'right'])
    layout.bodies.forEach((b, i) => { if (b.side === side) drawBody(ctx, b, frame.bodies[i], frame.body_com[i], X, Y, v); });
  for (let i = 0; i < frame.joints.length; i += 2) {
    disc(ctx, X(frame.joints[i]), Y(frame.joints[i + 1]), Math.max(2.5, 0.012 * v.pxPerM), '#fff', '#1a1a1a');
  }
  for (const p of frame.points) {
    if (opts.forces !== false) arrow(ctx, X(p[0]), Y(p[1]), X(p[0] + p[4]), Y(p[1] + p[5]));
    disc(ctx, X(p[0]), Y(p[1]), 3, p[6] ? '#d9261a' : '#fff', '#1a1a1a');
  }
  drawCom(ctx, X(frame.com[0]), Y(frame.com[1]), Math.max(4, 0.02 * v.pxPerM));
  if (opts.text) {
    ctx.fillStyle = '#1a1a1a';
    ctx.font = `${Math.max(11, 0.04 * canvas.height)}px "DejaVu Sans", sans-serif`;
    ctx.fillText(opts.text, 8, 20);
  }
}

function drawGround(ctx, canvas, v, X) {
  ctx.fillStyle = '#99c780';
  ctx.fillRect(0, v.groundY_px, canvas.width, canvas.height - v.groundY_px);
  ctx.strokeStyle = '#40662f';
  ctx.lineWidth = 1.5;
  ctx.beginPath();
  ctx.moveTo(0, v.groundY_px);
  ctx.lineTo(canvas.width, v.groundY_px);
  const half = (0.5 * canvas.width) / v.pxPerM;
  ctx.fillStyle = '#40662f';
  ctx.font = '10px "DejaVu Sans", sans-serif';
  // A tick every 0.1 m, a label every 0.5 m: motion over the ground shows when the view follows.
  for (let k = Math.floor((v.centerX_m - half) * 10); k <= Math.ceil((v.centerX_m + half) * 10); ++k) {
    const x = X(k / 10);
    ctx.moveTo(x, v.groundY_px);
    ctx.lineTo(x, v.groundY_px + (k % 5 === 0 ? 12 : 6));
    if (k % 5 === 0) ctx.fillText(`${k / 10} m`, x - 10, v.groundY_px + 24);
  }
  ctx.stroke();
}

function drawBody(ctx, body, xz, com, X, Y, v) {
  const fill = fills[body.side] || fills.centre;
  ctx.lineCap = 'round';
  if (body.kind === 'segment') {
    const width = Math.max(3, 2 * body.radius_m * v.pxPerM);
    for (const [w, c] of [[width + 2, edge], [width, fill]]) {
      ctx.lineWidth = w;
      ctx.strokeStyle = c;
      ctx.beginPath();
      ctx.moveTo(X(xz[0]), Y(xz[1]));
      ctx.lineTo(X(xz[2]), Y(xz[3]));
      ctx.stroke();
    }
  } else if (body.kind === 'polygon') {
    ctx.beginPath();
    for (let i = 0; i < xz.length; i += 2) ctx.lineTo(X(xz[i]), Y(xz[i + 1]));
    ctx.closePath();
    fillAndOutline(ctx, fill, edge, 1.5);
  } else if (body.kind === 'circle') {
    disc(ctx, X(xz[0]), Y(xz[1]), Math.max(2, body.radius_m * v.pxPerM), fill, edge);
  } else {
    ctx.lineWidth = 4;
    ctx.strokeStyle = fill;
    ctx.beginPath();
    for (let i = 0; i + 3 < xz.length; i += 4) {
      ctx.moveTo(X(xz[i]), Y(xz[i + 1]));
      ctx.lineTo(X(xz[i + 2]), Y(xz[i + 3]));
    }
    ctx.stroke();
    disc(ctx, X(com[0]), Y(com[1]), 3, fill, fill);
  }
}

function fillAndOutline(ctx, fill, stroke, width) {
  ctx.fillStyle = fill;
  ctx.fill();
  ctx.lineWidth = width;
  ctx.strokeStyle = stroke;
  ctx.stroke();
}

function disc(ctx, x, y, r, fill, stroke) {
  ctx.beginPath();
  ctx.arc(x, y, r, 0, 2 * Math.PI);
  fillAndOutline(ctx, fill, stroke, 1.2);
}

function arrow(ctx, x0, y0, x1, y1) {
  const length = Math.hypot(x1 - x0, y1 - y0);
  if (length < 1) return;
  ctx.strokeStyle = ctx.fillStyle = '#d9261a';
  ctx.lineWidth = 2;
  ctx.beginPath();
  ctx.moveTo(x0, y0);
  ctx.lineTo(x1, y1);
  ctx.stroke();
  const head = Math.min(8, 0.5 * length), ux = (x1 - x0) / length, uy = (y1 - y0) / length;
  ctx.beginPath();
  ctx.moveTo(x1, y1);
  ctx.lineTo(x1 - head * ux + 0.5 * head * uy, y1 - head * uy - 0.5 * head * ux);
  ctx.lineTo(x1 - head * ux - 0.5 * head * uy, y1 - head * uy + 0.5 * head * ux);
  ctx.closePath();
  ctx.fill();
}

// The centre of mass: a quartered disc.
function drawCom(ctx, x, y, r) {
  disc(ctx, x, y, r, '#fff', '#000');
  ctx.fillStyle = '#000';
  for (const q of [0, 2]) {
    ctx.beginPath();
    ctx.moveTo(x, y);
    ctx.arc(x, y, r, (q * Math.PI) / 2, ((q + 1) * Math.PI) / 2);
    ctx.closePath();
    ctx.fill();
  }
}
