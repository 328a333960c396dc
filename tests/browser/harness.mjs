// What the studio's browser tests share (node 18, playwright-core driving Debian's chromium,
// headless; nothing downloaded): start `bipedsim studio` on a workspace and read the one line it
// prints, open its URL in chromium, keep screenshots as artifacts and check they are not blank,
// and check that every control has a name a screen reader can say.
//
// A test is `node tests/browser/X_test.mjs --bipedsim BIN --artifacts DIR [--source DIR]`
// (tests/CMakeLists.txt registers them); it exits 0 when every check passes.
import { spawn } from 'node:child_process';
import { get } from 'node:http';
import { mkdirSync, mkdtempSync, writeFileSync, cpSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { inflateSync } from 'node:zlib';
import { createRequire } from 'node:module';

export function parseArgs(argv = process.argv.slice(2)) {
  const args = { bipedsim: '', artifacts: '', source: resolve(new URL('../..', import.meta.url).pathname) };
  for (let i = 0; i < argv.length; i += 2) args[argv[i].replace(/^--/, '')] = argv[i + 1];
  if (!args.bipedsim || !args.artifacts) throw new Error('usage: --bipedsim BIN --artifacts DIR [--source DIR]');
  args.bipedsim = resolve(args.bipedsim);
  args.artifacts = resolve(args.artifacts);
  args.source = resolve(args.source);
  mkdirSync(args.artifacts, { recursive: true });
  return args;
}

/// A fresh workspace folder holding a copy of the source's examples/ (scenarios, models).
export function makeWorkspace(args, name) {
  const folder = mkdtempSync(join(tmpdir(), `bipedsim-browser-${name}-`));
  cpSync(join(args.source, 'examples'), join(folder, 'examples'), { recursive: true });
  return folder;
}

/// Starts `bipedsim studio --no-open --workspace WS ...extra`; resolves to {url, port, token,
/// stop()} once it printed its line. stop() sends SIGINT and resolves to the exit code.
export function startStudio(args, workspace, extra = []) {
  const child = spawn(args.bipedsim, ['studio', '--no-open', '--workspace', workspace, ...extra],
    { cwd: workspace, stdio: ['ignore', 'pipe', 'pipe'] });
  let stderr = '';
  child.stderr.on('data', (d) => { stderr += d; });
  child.on('error', (e) => { stderr += `cannot start ${args.bipedsim}: ${e.message}`; });
  return new Promise((resolveStart, reject) => {
    let stdout = '';
    const timer = setTimeout(() => reject(new Error(`studio printed no URL in 20 s: ${stderr}`)), 20000);
    child.on('exit', (code) => reject(new Error(`studio exited ${code}: ${stderr}`)));
    child.stdout.on('data', (d) => {
      stdout += d;
      const m = /^studio: (http:\/\/127\.0\.0\.1:(\d+)\/\?token=([0-9a-f]+))\n/.exec(stdout);
      if (!m) return;
      clearTimeout(timer);
      child.removeAllListeners('exit');
      const exited = new Promise((r) => child.on('exit', (code) => r(code)));
      resolveStart({
        url: m[1], port: Number(m[2]), token: m[3], stderr: () => stderr,
        stop: () => { child.kill('SIGINT'); return exited; },
      });
    });
  });
}

/// Chromium, headless, from BIPEDSIM_CHROMIUM or Debian's /usr/bin/chromium.
export async function launchBrowser(args) {
  const require = createRequire(join(args.source, 'package.json'));
  const { chromium } = require('playwright-core');
  return chromium.launch({
    executablePath: process.env.BIPEDSIM_CHROMIUM || '/usr/bin/chromium',
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage'],
  });
}

/// A page at the studio's URL whose console errors and failed requests are collected in
/// page.problems (a test asserts it is empty at its end).
export async function openStudio(browser, studio, viewport = { width: 1280, height: 900 }) {
  const context = await browser.newContext({ viewport });
  const page = await context.newPage();
  page.problems = [];
  page.on('pageerror', (e) => page.problems.push(`page error: ${e.message}`));
  page.on('console', (m) => { if (m.type() === 'error') page.problems.push(`console: ${m.text()}`); });
  await page.goto(studio.url);
  return page;
}

/// Writes DIR/NAME.png and throws when it is blank: fewer than `minShare` of its pixels differ
/// from its most common colour.
export async function screenshot(page, args, name, minShare = 0.01) {
  const png = await page.screenshot({ fullPage: false });
  const file = join(args.artifacts, `${name}.png`);
  writeFileSync(file, png);
  const share = nonBackgroundShare(png);
  if (!(share >= minShare))
    throw new Error(`${file} is blank: ${(100 * share).toFixed(3)} % of its pixels differ from the background`);
  return file;
}

/// The share of a PNG's pixels (8-bit RGB or RGBA, non-interlaced, as chromium writes them)
/// that differ from its most common colour.
export function nonBackgroundShare(png) {
  let offset = 8, width = 0, height = 0, channels = 0;
  const idat = [];
  while (offset < png.length) {
    const length = png.readUInt32BE(offset);
    const type = png.toString('ascii', offset + 4, offset + 8);
    const data = png.subarray(offset + 8, offset + 8 + length);
    if (type === 'IHDR') {
      width = data.readUInt32BE(0); height = data.readUInt32BE(4);
      const colorType = data[9];
      if (data[8] !== 8 || data[12] !== 0 || (colorType !== 2 && colorType !== 6))
        throw new Error('a PNG that is not 8-bit RGB(A), non-interlaced');
      channels = colorType === 6 ? 4 : 3;
    } else if (type === 'IDAT') idat.push(data);
    offset += 12 + length;
  }
  const raw = inflateSync(Buffer.concat(idat));
  const stride = width * channels;
  const pixels = Buffer.alloc(height * stride);
  for (let y = 0; y < height; ++y) {
    const filter = raw[y * (stride + 1)];
    const line = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let x = 0; x < stride; ++x) {
      const a = x >= channels ? pixels[y * stride + x - channels] : 0;
      const b = y > 0 ? pixels[(y - 1) * stride + x] : 0;
      const c = x >= channels && y > 0 ? pixels[(y - 1) * stride + x - channels] : 0;
      let predictor = 0;
      if (filter === 1) predictor = a;
      else if (filter === 2) predictor = b;
      else if (filter === 3) predictor = (a + b) >> 1;
      else if (filter === 4) {
        const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
        predictor = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      }
      pixels[y * stride + x] = (line[x] + predictor) & 255;
    }
  }
  const counts = new Map();
  for (let i = 0; i < pixels.length; i += channels) {
    const key = (pixels[i] << 16) | (pixels[i + 1] << 8) | pixels[i + 2];
    counts.set(key, (counts.get(key) || 0) + 1);
  }
  const most = Math.max(...counts.values());
  return 1 - most / (width * height);
}

/// The controls (buttons, inputs, selects) a screen reader could not name.
export async function unnamedControls(page) {
  return page.evaluate(() => {
    const unnamed = [];
    for (const el of document.querySelectorAll('button, input, select, textarea, [role=slider]')) {
      if (el.type === 'hidden' || el.closest('[hidden]')) continue;
      const labelled = el.getAttribute('aria-label') || el.getAttribute('aria-labelledby') ||
        (el.labels && el.labels.length > 0) || el.title ||
        (el.tagName === 'BUTTON' && el.textContent.trim());
      if (!labelled) unnamed.push(el.outerHTML.slice(0, 120));
    }
    return unnamed;
  });
}

/// Runs the named checks in order, printing each; exits 1 at the first that throws.
export async function runChecks(name, body) {
  const started = Date.now();
  try {
    await body();
    console.log(`${name}: every check passed (${((Date.now() - started) / 1000).toFixed(1)} s)`);
    process.exit(0);
  } catch (e) {
    console.error(`${name}: FAILED: ${e.stack || e.message}`);
    process.exit(1);
  }
}

export function check(condition, message) {
  if (!condition) throw new Error(message);
  console.log(`  ok: ${message}`);
}

export function removeWorkspace(folder) {
  rmSync(folder, { recursive: true, force: true });
}

/// GET `url` from node, without the browser's cookie; resolves to the status code.
export function statusWithoutCookie(url) {
  return new Promise((resolveStatus, reject) => {
    get(url, (res) => { res.resume(); resolveStatus(res.statusCode); }).on('error', reject);
  });
}

/// The frame of every browser test: a fresh workspace, `bipedsim studio --no-open` on it (extra
/// arguments after), chromium at its URL; then body(page, studio, workspace). Whatever happens,
/// the browser is closed, the studio stopped with Ctrl-C (exit 0 checked) and the workspace
/// removed; when body returns, the page must have logged no script error.
export async function withStudioPage(args, name, extra, body) {
  const workspace = makeWorkspace(args, name);
  const studio = await startStudio(args, workspace, extra);
  const browser = await launchBrowser(args);
  try {
    const page = await openStudio(browser, studio);
    await page.waitForFunction(() => document.title.startsWith('bipedsim studio '));
    await body(page, studio, workspace);
    check(page.problems.length === 0, `no script errors ${page.problems.join('; ')}`);
  } finally {
    await browser.close();
    const code = await studio.stop();
    check(code === 0, `Ctrl-C stops the studio with exit 0 (${code})`);
    removeWorkspace(workspace);
  }
}
