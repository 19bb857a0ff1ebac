// What the browser tests share: paths, the dexhand binary, headless
// Chromium driven by playwright-core, pixels of a screenshot.
//
// Chromium is Debian's (/usr/bin/chromium, or $CHROMIUM); playwright-core
// never downloads a browser of its own. Software WebGL for machines
// without a GPU (CI), the flags of launchBrowser:
//   --use-angle=swiftshader      WebGL through ANGLE on SwiftShader, Chromium's CPU renderer
//   --enable-unsafe-swiftshader  let WebGL use SwiftShader (newer Chromium refuses the
//                                software fallback without it)
//   --ignore-gpu-blocklist       do not turn WebGL off for an unknown or missing GPU
//   --no-sandbox                 CI runs as root, where Chromium's sandbox cannot start

import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { PNG } from 'pngjs';

export const WEB_DIR = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
export const REPO = path.resolve(WEB_DIR, '../..');
const TARGET = process.env.CARGO_TARGET_DIR ?? path.join(REPO, 'target');
/** The dexhand binary under test. */
export const DEXHAND = process.env.DEXHAND_BIN ?? path.join(TARGET, 'release', 'dexhand');
/** Where the screenshots and pages are kept. */
export const ARTEFACTS = path.join(TARGET, 'view-tests');
mkdirSync(ARTEFACTS, { recursive: true });

/** Runs dexhand with `args`, returns its standard output. */
export function dexhand(args) {
  return execFileSync(DEXHAND, args, { encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });
}

/**
 * `models/<entry>` of the third-party data folder: `$DEXHAND_SHARED` when
 * set, else the first `shared/` beside an ancestor of the checkout (the rule
 * of scripts/shared_dir.sh).
 */
export function sharedModel(entry) {
  if (process.env.DEXHAND_SHARED) {
    const candidate = path.join(process.env.DEXHAND_SHARED, 'models', entry);
    if (existsSync(candidate)) {
      return candidate;
    }
    throw new Error(`${candidate} (from DEXHAND_SHARED) not found`);
  }
  for (let dir = REPO; dir !== path.dirname(dir); dir = path.dirname(dir)) {
    const candidate = path.join(dir, 'shared', 'models', entry);
    if (existsSync(candidate)) {
      return candidate;
    }
  }
  throw new Error(`shared/models/${entry} not found beside ${REPO}; set DEXHAND_SHARED`);
}

/** Every built-in hand and the real Allegro and LEAP hands. */
export const MODELS = [
  'seed_finger',
  'seed_finger_coupled',
  'seed_hand',
  'biomimetic_hand',
  'modular_hand',
  sharedModel('allegro_hand/allegro_hand_right.urdf'),
  sharedModel('leap_hand/leap_hand_right.urdf'),
];

/** Headless Chromium with software WebGL (flags above). */
export function launchBrowser() {
  return chromium.launch({
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    args: ['--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist', '--no-sandbox'],
  });
}

/**
 * Opens the page at `file` offline (no network at all) and waits for the
 * viewer; `problems` collects page errors, console errors and failed requests.
 */
export async function openPage(browser, file) {
  const context = await browser.newContext({ offline: true, viewport: { width: 1100, height: 760 }, deviceScaleFactor: 1 });
  const page = await context.newPage();
  const problems = [];
  page.on('pageerror', (error) => problems.push(`page error: ${error.message}`));
  page.on('console', (message) => {
    if (message.type() === 'error') {
      problems.push(`console error: ${message.text()}`);
    }
  });
  page.on('requestfailed', (request) => problems.push(`failed request: ${request.url().slice(0, 120)}`));
  await page.goto(`file://${file}`);
  await page.waitForFunction(() => window.dexhandView?.ready === true, null, { timeout: 30000 });
  return { page, problems, close: () => context.close() };
}

/** Sets a range input of the page to `value` as a user drag would (an `input` event). */
export async function setRange(page, selector, value) {
  await page.$eval(
    selector,
    (input, v) => {
      input.value = String(v);
      input.dispatchEvent(new Event('input', { bubbles: true }));
    },
    value,
  );
}

/** A screenshot of the 3D view's canvas, saved under ARTEFACTS, decoded. */
export async function screenshot(page, name) {
  const file = path.join(ARTEFACTS, `${name}.png`);
  await page.evaluate(() => window.dexhandView.render());
  await page.locator('#view canvas').first().screenshot({ path: file });
  return PNG.sync.read(readFileSync(file));
}

/** The id buffer of the view: body index + 1 per pixel, 0 for the background (the hand left out unless `withHand`). */
export async function idBuffer(page, withObjects, withHand = true) {
  return page.evaluate(([objects, hand]) => window.dexhandView.idBuffer({ withObjects: objects, withHand: hand }), [withObjects, withHand]);
}

/** Distance (px) from (x, y) to the nearest pixel whose id is in `ids`, within `radius`. */
export function nearestPixel(buffer, x, y, ids, radius) {
  let best = Infinity;
  const [cx, cy] = [Math.floor(x), Math.floor(y)];
  for (let dy = -radius; dy <= radius; dy++) {
    for (let dx = -radius; dx <= radius; dx++) {
      const [px, py] = [cx + dx, cy + dy];
      if (px < 0 || py < 0 || px >= buffer.width || py >= buffer.height) {
        continue;
      }
      if (ids.includes(buffer.ids[py * buffer.width + px])) {
        best = Math.min(best, Math.hypot(dx, dy));
      }
    }
  }
  return best;
}

/** The product of two poses of 12 numbers ([R p] rows). */
function composePoses(a, b) {
  return Array.from({ length: 12 }, (_, k) => {
    const [i, j] = [Math.floor(k / 4), k % 4];
    const sum = [0, 1, 2].reduce((acc, m) => acc + a[4 * i + m] * b[4 * m + j], 0);
    return j === 3 ? sum + a[4 * i + 3] : sum;
  });
}

/**
 * Largest difference between the page's frame poses (12 numbers each, m)
 * and dexhand's: the positions of `dexhand fk MODEL --q Q --all-frames --json`
 * (mm) and the 4 × 4 frame matrices of `dexhand eval` at the same q, both
 * placed at `base` (the hand base's world pose, 12 numbers) when given.
 */
export function fkError(model, q, pagePoses, frames, base = null) {
  const argument = q.map(String).join(',');
  const report = JSON.parse(dexhand(['fk', model, '--q', argument, '--all-frames', '--json']));
  const states = path.join(ARTEFACTS, 'fk-state.json');
  writeFileSync(states, JSON.stringify([{ q }]));
  const evaluated = JSON.parse(dexhand(['eval', model, '--states', states])).states[0].frames;
  let worst = 0;
  report.frames.forEach((record, k) => {
    if (record.frame !== frames[k].name) {
      throw new Error(`frame ${k} is ${record.frame} in dexhand fk, ${frames[k].name} in the page`);
    }
    const pose = pagePoses[k];
    const matrix = evaluated[record.frame].slice(0, 3).flat();
    const position = [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0];
    record.position_mm.forEach((mm, i) => {
      position[4 * i + 3] = mm / 1000;
    });
    const [expected, expectedPosition] = base ? [composePoses(base, matrix), composePoses(base, position)] : [matrix, position];
    [3, 7, 11].forEach((e) => {
      worst = Math.max(worst, Math.abs(pose[e] - expectedPosition[e]));
    });
    expected.forEach((v, e) => {
      worst = Math.max(worst, Math.abs(pose[e] - v));
    });
  });
  return worst;
}
