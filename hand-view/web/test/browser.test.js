// The pages of `dexhand view` in headless Chromium (see harness.js for the
// browser and its software-WebGL flags): each loads offline without an
// error; the sliders give dexhand's forward kinematics; the rendered hand
// covers the pixels where dexhand's FK projects the fingertips; the time
// slider's end shows the run's final pose and the contact colours.

import assert from 'node:assert/strict';
import { createHash } from 'node:crypto';
import { readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { after, before, test } from 'node:test';
import { chainTo } from '#kinematics';
import {
  ARTEFACTS, MODELS, WEB_DIR, dexhand, fkError, idBuffer, launchBrowser, nearestPixel, openPage, screenshot, setRange, sharedModel,
} from './harness.js';

let browser;
before(async () => {
  browser = await launchBrowser();
});
after(async () => {
  await browser?.close();
});

const sceneOf = (page) => page.evaluate(() => JSON.parse(document.getElementById('dexhand-scene').textContent));
const nameOf = (model) => path.basename(model, '.urdf');

/** Share of the pixels of a screenshot that differ from the page background. */
function drawnFraction(png) {
  let drawn = 0;
  for (let k = 0; k < png.width * png.height; k++) {
    const [r, g, b] = png.data.subarray(4 * k, 4 * k + 3);
    if (Math.max(Math.abs(r - 0xf4), Math.abs(g - 0xf4), Math.abs(b - 0xf4)) > 8) {
      drawn += 1;
    }
  }
  return drawn / (png.width * png.height);
}

test('the CDN page loads the installed three.js files, pinned by their SRI hash', () => {
  const file = path.join(ARTEFACTS, 'cdn.html');
  dexhand(['view', 'seed_finger', '-o', file]);
  const html = readFileSync(file, 'utf8');
  const map = JSON.parse(html.match(/<script type="importmap">(.*?)<\/script>/s)[1]);
  const installed = path.join(WEB_DIR, 'node_modules', 'three');
  const { version } = JSON.parse(readFileSync(path.join(installed, 'package.json'), 'utf8'));
  const urls = Object.keys(map.integrity);
  assert.equal(urls.length, 3);
  for (const url of urls) {
    const [, pinned, inPackage] = url.match(/^https:\/\/cdn\.jsdelivr\.net\/npm\/three@([^/]+)\/(.+)$/);
    assert.equal(pinned, version);
    const hash = createHash('sha384').update(readFileSync(path.join(installed, inPackage))).digest('base64');
    assert.equal(map.integrity[url], `sha384-${hash}`, url);
    assert.ok(Object.values(map.imports).includes(url), `${url} is imported`);
  }
});

test('every model loads offline without error and its sliders give dexhand fk poses to 1e-9', async (t) => {
  let worst = 0;
  for (const model of MODELS) {
    const file = path.join(ARTEFACTS, `${nameOf(model)}.html`);
    dexhand(['view', model, '--inline-js', '-o', file]);
    const { page, problems, close } = await openPage(browser, file);
    const { tree } = await sceneOf(page);
    const wanted = tree.coordinates.map((c, i) => c.lower + (0.15 + 0.7 * ((0.37 * (i + 1)) % 1)) * (c.upper - c.lower));
    await page.evaluate((values) => {
      values.forEach((v, i) => {
        const input = window.dexhandView.sliders[i];
        input.value = String(v);
        input.dispatchEvent(new Event('input', { bubbles: true }));
      });
    }, wanted);
    const { posture, poses } = await page.evaluate(() => ({
      posture: window.dexhandView.state.posture,
      poses: window.dexhandView.framePoses(),
    }));
    posture.forEach((v, i) => assert.ok(Math.abs(v - wanted[i]) < 1e-12, `${model}: slider ${i} is at ${v}, not ${wanted[i]}`));
    const error = fkError(model, posture, poses, tree.frames);
    assert.ok(error < 1e-9, `${model}: page poses differ from dexhand fk by ${error}`);
    worst = Math.max(worst, error);
    const shot = await screenshot(page, `model-${nameOf(model)}`);
    assert.ok(drawnFraction(shot) > 0.02, `${model}: the view is blank`);
    assert.deepEqual(problems, [], model);
    await close();
  }
  t.diagnostic(`largest difference from dexhand fk over ${MODELS.length} models: ${worst.toExponential(2)}`);
});

test('the rendered hand covers the pixels where dexhand fk projects each fingertip', async (t) => {
  const cases = [
    ['seed_hand', '0.3,0.3,0.2,0.1, 0,0.5,0.4,0.3, 0,0.6,0.5,0.3, 0,0.7,0.5,0.3, 0,0.8,0.5,0.3'],
    [sharedModel('allegro_hand/allegro_hand_right.urdf'), null],
    [sharedModel('leap_hand/leap_hand_right.urdf'), null],
  ];
  for (const [model, q] of cases) {
    const file = path.join(ARTEFACTS, `tips-${nameOf(model)}.html`);
    const posture = q ? ['--q', q.replaceAll(' ', '')] : [];
    dexhand(['view', model, ...posture, '--inline-js', '-o', file]);
    const { page, problems, close } = await openPage(browser, file);
    const { tree, fingers } = await sceneOf(page);
    const fk = JSON.parse(dexhand(['fk', model, ...posture, '--json']));
    const tips = fk.fingertips.map((record) => record.position_mm.map((mm) => mm / 1000));
    const pixels = await page.evaluate((points) => window.dexhandView.project(points), tips);
    const buffer = await idBuffer(page, false);
    // Ids of a finger's links (body index + 1): the chain from the palm to its tip, palm left out.
    const links = (finger) => chainTo(tree, tree.frames[finger.tip_frame].body).slice(1).map((b) => b + 1);
    const offsets = fingers.map((finger, f) => ({
      finger: nearestPixel(buffer, pixels[f][0], pixels[f][1], links(finger), 12),
      distal: nearestPixel(buffer, pixels[f][0], pixels[f][1], links(finger).slice(-1), 12),
    }));
    await screenshot(page, `tips-${nameOf(model)}`);
    await page.screenshot({ path: path.join(ARTEFACTS, `tips-${nameOf(model)}-page.png`) });
    const named = fingers.map((finger, f) => `${finger.name} ${offsets[f].finger.toFixed(1)} (${offsets[f].distal.toFixed(1)})`);
    t.diagnostic(`${nameOf(model)}: px from each projected tip to its finger (to its distal link): ${named.join(', ')}`);
    offsets.forEach((offset, f) => assert.ok(offset.finger <= 1, `${nameOf(model)} ${fingers[f].name}: its finger is ${offset.finger} px from the projected tip`));
    assert.deepEqual(problems, [], model);
    await close();
  }
});

/** Median colour [r, g, b] of the screenshot pixels whose id is `id`. */
function medianColour(png, buffer, id) {
  const channels = [[], [], []];
  buffer.ids.forEach((value, k) => {
    if (value === id) {
      channels.forEach((c, i) => c.push(png.data[4 * k + i]));
    }
  });
  assert.ok(channels[0].length > 20, `object ${id} shows ${channels[0].length} pixels`);
  return channels.map((c) => c.sort((a, b) => a - b)[Math.floor(c.length / 2)]);
}

const isWhite = ([r, g, b]) => Math.min(r, g, b) > 150 && Math.max(r, g, b) - Math.min(r, g, b) < 30;
const isYellow = ([r, g, b]) => r > 150 && g > 120 && b < 0.6 * Math.min(r, g);
const isGreen = ([r, g, b]) => g > 1.3 * r && g > 1.3 * b;

test('the end of the time slider shows the run\'s final pose and its contact colours', async (t) => {
  const run = path.join(ARTEFACTS, 'run.csv');
  const target = '0,0.6,0.4,0.3,0,0.8,0.6,0.4,0,0.8,0.6,0.4,0,0.8,0.6,0.4,0,0.8,0.6,0.4';
  dexhand(['simulate', 'seed_hand', '--duration', '0.4', '--target', target, '--kp', '0.5', '--kd', '0.01', '--csv', run]);
  const rows = readFileSync(run, 'utf8').trim().split('\n');
  const nq = (rows[0].split(',').length - 3) / 3;
  const last = rows[rows.length - 1].split(',').map(Number);
  const [finalTime, finalQ] = [last[0], last.slice(1, 1 + nq)];
  const fk = JSON.parse(dexhand(['fk', 'seed_hand', '--q', finalQ.map(String).join(','), '--json']));
  const tip = (name) => fk.fingertips.find((r) => r.finger === name).position_mm;
  const [index, middle, ring] = [tip('index'), tip('middle'), tip('ring')];
  const between = middle.map((m, i) => (m + ring[i]) / 2);
  const gap = Math.hypot(...middle.map((m, i) => m - ring[i]));
  const ball = ([x, y, z], radius) => `sphere:r=${radius}mm,px=${x}mm,py=${y}mm,pz=${z}mm`;
  const file = path.join(ARTEFACTS, 'run.html');
  dexhand(['view', 'seed_hand', '--run', run, '--object', ball(index, 5), '--object', ball(between, gap / 2 + 1), '--inline-js', '-o', file]);
  const { page, problems, close } = await openPage(browser, file);
  const { tree, motion } = await sceneOf(page);

  const start = await screenshot(page, 'run-start');
  const startIds = await idBuffer(page, true);
  const startColours = [0, 1].map((k) => medianColour(start, startIds, startIds.objectId + k));
  assert.ok(startColours.every(isWhite), `at t = 0 no finger touches a ball: ${JSON.stringify(startColours)}`);

  await setRange(page, '#time', motion.time.length - 1);
  const shown = await page.evaluate(() => ({
    sample: window.dexhandView.state.sample,
    poses: window.dexhandView.framePoses(),
    fingers: window.dexhandView.contactFingers(),
    label: document.getElementById('time-label').textContent,
  }));
  assert.equal(shown.sample, motion.time.length - 1);
  assert.equal(motion.time[shown.sample], finalTime);
  assert.ok(shown.label.includes(finalTime.toFixed(3)), shown.label);
  const error = fkError('seed_hand', finalQ, shown.poses, tree.frames);
  assert.ok(error < 1e-9, `the end of the slider differs from dexhand fk of the run's last posture by ${error}`);
  assert.deepEqual(shown.fingers[0], ['index']);
  assert.deepEqual([...shown.fingers[1]].sort(), ['middle', 'ring']);
  const end = await screenshot(page, 'run-end');
  await page.screenshot({ path: path.join(ARTEFACTS, 'run-end-page.png') });
  const endIds = await idBuffer(page, true);
  const [one, several] = [0, 1].map((k) => medianColour(end, endIds, endIds.objectId + k));
  assert.ok(isYellow(one), `one finger on ball 1: yellow, got ${one}`);
  assert.ok(isGreen(several), `two fingers on ball 2: green, got ${several}`);
  assert.deepEqual(problems, []);
  t.diagnostic(`final pose error ${error.toExponential(2)}; colours at t = 0 ${JSON.stringify(startColours)}, at the end ${JSON.stringify([one, several])}`);
  await close();
});

test('the collision view lists the closest pairs and loads offline without error', async () => {
  const file = path.join(ARTEFACTS, 'collide.html');
  dexhand(['collide', 'seed_hand', '--q', '0,0,0,0,-0.35,0,0,0,0.35,0,0,0,0,0,0,0,0,0,0,0', '--top', '5', '--view', file, '--inline-js']);
  const { page, problems, close } = await openPage(browser, file);
  const items = await page.$$eval('#witness-list li', (list) => list.map((li) => li.textContent));
  assert.equal(items.length, 5);
  assert.ok(items[0].includes('(colliding)'), items[0]);
  await screenshot(page, 'collide');
  assert.deepEqual(problems, []);
  await close();
});

test('a URDF\'s visuals are drawn on their links, its collision geometry on demand', async () => {
  writeFileSync(path.join(ARTEFACTS, 'wedge.obj'), 'v 0 0 0\nv 0.01 0 0\nv 0 0.01 0\nv 0 0 0.01\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n');
  const urdf = path.join(ARTEFACTS, 'visual_palm.urdf');
  writeFileSync(urdf, `<robot name="visual_palm">
    <link name="palm">
      <visual><origin xyz="0.05 0 0"/><geometry><box size="0.03 0.03 0.03"/></geometry></visual>
      <collision><geometry><sphere radius="0.01"/></geometry></collision>
    </link>
    <link name="finger"><visual><origin xyz="0 0 0.03"/><geometry><mesh filename="wedge.obj"/></geometry></visual></link>
    <joint name="j" type="revolute"><parent link="palm"/><child link="finger"/><origin xyz="0 0 0.02"/>
      <axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  </robot>`);
  const file = path.join(ARTEFACTS, 'visual_palm.html');
  dexhand(['view', urdf, '--inline-js', '-o', file]);
  const { page, problems, close } = await openPage(browser, file);
  const [box, sphere, wedge] = await page.evaluate((points) => window.dexhandView.project(points), [[0.05, 0, 0], [0, 0, 0], [0.002, 0.002, 0.052]]);
  const idAt = (buffer, [x, y]) => buffer.ids[Math.floor(y) * buffer.width + Math.floor(x)];
  const visual = await idBuffer(page, false);
  assert.deepEqual([idAt(visual, box), idAt(visual, sphere), idAt(visual, wedge)], [1, 0, 2], 'palm box, no sphere, finger mesh');
  await page.click('#show-collision');
  const both = await idBuffer(page, false);
  assert.equal(idAt(both, sphere), 1, 'the collision sphere is drawn on demand');
  await screenshot(page, 'visual_palm');
  assert.deepEqual(problems, []);
  await close();
});

test('a grasp of dexhand grasp plays with the hand at the palm pose, the moving object, its contact colours and forces', async (t) => {
  const model = sharedModel('allegro_hand/allegro_hand_right.urdf');
  const file = path.join(ARTEFACTS, 'grasp.json');
  dexhand(['grasp', model, '--object', 'plastic-cylinder', '--duration', '0.1', '--out', file, '--record-every', '5']);
  const outcome = JSON.parse(readFileSync(file, 'utf8'));
  const html = path.join(ARTEFACTS, 'grasp.html');
  dexhand(['view', model, '--grasp', file, '--inline-js', '-o', html]);
  const { page, problems, close } = await openPage(browser, html);
  const { tree, motion } = await sceneOf(page);
  assert.equal(motion.time.length, outcome.samples.length, 'no thinning below 600 samples');
  const [w, x, y, z] = outcome.palm_orientation;
  const rotation = [
    [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
    [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
    [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
  ];
  const palm = rotation.flatMap((row, i) => [...row, outcome.palm_position[i]]);
  assert.ok(Math.abs(rotation[0][0] - 1) > 0.1, 'the Allegro palm is turned: the test sees the base pose');
  const colourName = { none: 'white', 'one-finger': 'yellow', 'several-fingers': 'green' };
  const isColour = { white: isWhite, yellow: isYellow, green: isGreen };
  const firstOne = outcome.samples.findIndex((s) => s.status === 'one-finger');
  const last = outcome.samples.length - 1;
  assert.ok(firstOne > 0 && outcome.samples[last].status === 'several-fingers', 'the grasp touches with one finger, then holds with several');
  const shown = [];
  for (const [name, sample] of [['start', 0], ['one-finger', firstOne], ['end', last]]) {
    await setRange(page, '#time', sample);
    const recorded = outcome.samples[sample];
    const state = await page.evaluate(() => ({
      poses: window.dexhandView.framePoses(),
      fingers: window.dexhandView.contactFingers()[0],
      arrows: window.dexhandView.forceArrows()[0],
      origin: window.dexhandView.objectOrigins()[0],
    }));
    const error = fkError(model, recorded.q, state.poses, tree.frames, palm);
    assert.ok(error < 1e-9, `${name}: the hand differs from the palm pose · dexhand fk by ${error}`);
    const touching = [...new Set(recorded.contacts.filter((c) => c.touching && c.finger).map((c) => c.finger))];
    assert.deepEqual(state.fingers, touching, `${name}: the fingers shown are the recorded touching fingers`);
    const origin = Math.hypot(...state.origin.map((v, i) => v - recorded.object_position[i]));
    assert.ok(origin < 1e-12, `${name}: the object is ${origin} m from its recorded position`);
    const pushing = recorded.contacts.filter((c) => Math.hypot(...c.force) > 0).length;
    assert.ok(state.arrows <= pushing && (pushing === 0 || state.arrows > 0), `${name}: ${state.arrows} force arrows for ${pushing} links pushing`);
    const png = await screenshot(page, `grasp-${name}`);
    const ids = await idBuffer(page, true);
    const colour = medianColour(png, ids, ids.objectId);
    const expected = colourName[recorded.status];
    assert.ok(isColour[expected](colour), `${name} (${recorded.status}): ${expected}, got ${colour}`);
    const [[px, py]] = await page.evaluate((p) => window.dexhandView.project(p), [recorded.object_position]);
    const objectOnly = await idBuffer(page, true, false);
    assert.ok(nearestPixel(objectOnly, px, py, [ids.objectId], 1) === 0, `${name}: the object is drawn where its recorded centre projects`);
    shown.push(`${name} t = ${recorded.time.toFixed(2)} s ${recorded.status} ${JSON.stringify(colour)} ${state.arrows} arrows, fk ${error.toExponential(1)}`);
  }
  await page.screenshot({ path: path.join(ARTEFACTS, 'grasp-end-page.png') });
  assert.deepEqual(problems, []);
  t.diagnostic(shown.join('; '));
  await close();
});
