// The page of `dexhand view`: the scene JSON of hand_view::Scene drawn with
// three.js. Body poses come from the embedded run (computed by dexhand) or,
// for the coordinate sliders, from the exported tree through #kinematics.
// window.dexhandView exposes the state for the browser tests.

import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { CSS2DObject, CSS2DRenderer } from 'three/addons/renderers/CSS2DRenderer.js';
import { bodyPoses, chainTo, framePoses } from '#kinematics';
import { contactAt, contactColour } from '#contacts';
import { drawPlots } from '#plots';

const scene = JSON.parse(document.getElementById('dexhand-scene').textContent);
const { tree, motion } = scene;

THREE.Object3D.DEFAULT_UP.set(0, 0, 1);
const FINGER_COLOURS = [0xc0504d, 0x4f81bd, 0x9bbb59, 0x8064a2, 0xf79646, 0x4bacc6];
const PALM_COLOUR = 0x9a9a9a;

/** Sets a three.js object's local matrix from a 12-number pose. */
function setPose(object, p) {
  object.matrix.set(p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8], p[9], p[10], p[11], 0, 0, 0, 1);
  object.matrixWorldNeedsUpdate = true;
}

/** A group positioned by its own matrix only. */
function fixedGroup(pose) {
  const group = new THREE.Group();
  group.matrixAutoUpdate = false;
  if (pose) {
    setPose(group, pose);
  }
  return group;
}

/** The three.js geometry of a hand_view::ViewShape. */
function shapeGeometry(shape) {
  switch (shape.kind) {
    case 'capsule':
      return new THREE.CapsuleGeometry(shape.radius, 2 * shape.half_length, 8, 24).rotateX(Math.PI / 2);
    case 'cylinder':
      return new THREE.CylinderGeometry(shape.radius, shape.radius, 2 * shape.half_length, 32).rotateX(Math.PI / 2);
    case 'box': {
      const [x, y, z] = shape.half_extents;
      return new THREE.BoxGeometry(2 * x, 2 * y, 2 * z);
    }
    case 'sphere':
      return new THREE.SphereGeometry(shape.radius, 32, 16);
    case 'mesh': {
      const geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', new THREE.Float32BufferAttribute(shape.vertices, 3));
      geometry.setIndex(shape.triangles);
      const flat = geometry.toNonIndexed();
      flat.computeVertexNormals();
      return flat;
    }
    default:
      throw new Error(`unknown shape kind ${shape.kind}`);
  }
}

// Which finger each body belongs to (-1: the palm and bodies on no finger).
const bodyFinger = tree.bodies.map(() => -1);
scene.fingers.forEach((finger, f) => {
  for (const body of chainTo(tree, tree.frames[finger.tip_frame].body)) {
    if (body > 0 && bodyFinger[body] < 0) {
      bodyFinger[body] = f;
    }
  }
});

// Renderer, camera, controls.
const container = document.getElementById('view');
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio);
container.appendChild(renderer.domElement);
const labels = new CSS2DRenderer();
labels.domElement.style.position = 'absolute';
labels.domElement.style.top = '0';
labels.domElement.style.pointerEvents = 'none';
container.appendChild(labels.domElement);
const world = new THREE.Scene();
world.background = new THREE.Color(0xf4f4f4);
world.add(new THREE.HemisphereLight(0xffffff, 0x8d8d8d, 2.0));
const sun = new THREE.DirectionalLight(0xffffff, 2.0);
sun.position.set(1, -1, 2);
world.add(sun);
const camera = new THREE.PerspectiveCamera(35, 1, 1e-3, 100);
const controls = new OrbitControls(camera, renderer.domElement);

// Bodies and their geometry.
const bodies = tree.bodies.map(() => fixedGroup(null));
const hand = new THREE.Group();
bodies.forEach((body) => hand.add(body));
world.add(hand);
/** Meshes of the geometries `list` on their bodies, coloured by finger. */
function bodyMeshes(list) {
  return list.map((g) => {
    const finger = bodyFinger[g.body];
    const colour = finger < 0 ? PALM_COLOUR : FINGER_COLOURS[finger % FINGER_COLOURS.length];
    const mesh = new THREE.Mesh(
      shapeGeometry(g.shape),
      new THREE.MeshStandardMaterial({ color: colour, roughness: 0.6, metalness: 0.05, flatShading: g.shape.kind === 'mesh' }),
    );
    mesh.matrixAutoUpdate = false;
    setPose(mesh, g.placement);
    mesh.userData.id = g.body + 1;
    bodies[g.body].add(mesh);
    return mesh;
  });
}
const collisionMeshes = bodyMeshes(scene.geometries);
const visualMeshes = bodyMeshes(scene.visuals);
const meshes = [...collisionMeshes, ...visualMeshes];

// Frames: every frame's axes on demand, the palm frame and labelled fingertips always.
const frameAxes = [];
const tipMarkers = [];
const tipLabels = [];
tree.frames.forEach((frame, index) => {
  const group = fixedGroup(frame.placement);
  bodies[frame.body].add(group);
  const axes = new THREE.AxesHelper(0.012);
  group.add(axes);
  frameAxes.push(axes);
  const finger = scene.fingers.findIndex((f) => f.tip_frame === index);
  if (finger >= 0) {
    const element = document.createElement('div');
    element.className = 'tip-label';
    element.textContent = scene.fingers[finger].name;
    const label = new CSS2DObject(element);
    label.center.set(-0.1, 1.2);
    group.add(label);
    tipLabels.push(label);
    const marker = new THREE.Mesh(new THREE.SphereGeometry(0.0015, 12, 8), new THREE.MeshBasicMaterial({ color: 0x000000 }));
    group.add(marker);
    tipMarkers.push(marker);
  }
});
const palmFrame = new THREE.AxesHelper(0.03);
bodies[0].add(palmFrame);
const palmElement = document.createElement('div');
palmElement.className = 'tip-label';
palmElement.textContent = `palm (${tree.bodies[0]})`;
const palmLabel = new CSS2DObject(palmElement);
palmFrame.add(palmLabel);
tipLabels.push(palmLabel);

// Joint axes: an arrow along each joint's axis at its joint frame.
const jointAxes = [];
tree.joints.forEach((joint) => {
  const group = fixedGroup(joint.placement);
  const arrow = new THREE.ArrowHelper(new THREE.Vector3(...joint.axis), new THREE.Vector3(), 0.02, 0xff00ff, 0.005, 0.003);
  group.add(arrow);
  bodies[joint.parent].add(group);
  jointAxes.push(arrow);
});

// Objects coloured by contact (their parts share one material), with their
// contact points and the force arrows of a simulated grasp.
const objects = scene.objects.map((object) => {
  const material = new THREE.MeshStandardMaterial({ color: 0xffffff, roughness: 0.8, emissive: 0xffffff, emissiveIntensity: 0.25, transparent: true, opacity: 0.85 });
  const group = fixedGroup(object.pose);
  const parts = object.parts.map((part) => {
    const mesh = new THREE.Mesh(shapeGeometry(part.shape), material);
    mesh.matrixAutoUpdate = false;
    setPose(mesh, part.placement);
    group.add(mesh);
    return mesh;
  });
  world.add(group);
  const points = new THREE.Group();
  const arrows = new THREE.Group();
  world.add(points, arrows);
  return { object, group, parts, material, points, arrows };
});
const contactPointGeometry = new THREE.SphereGeometry(0.0012, 10, 6);
const contactPointMaterial = new THREE.MeshBasicMaterial({ color: 0xd00000 });
const largestForce = Math.max(0, ...objects.flatMap(({ object }) => object.contacts.flatMap((c) => c.forces.map((f) => Math.hypot(...f)))));

// Witness points of a collision report.
const witness = new THREE.Group();
for (const pair of scene.witness_pairs) {
  const colour = pair.colliding ? 0xe00000 : 0xff8c00;
  const line = new THREE.Line(
    new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(...pair.first), new THREE.Vector3(...pair.second)]),
    new THREE.LineBasicMaterial({ color: colour }),
  );
  witness.add(line);
  for (const p of [pair.first, pair.second]) {
    const dot = new THREE.Mesh(contactPointGeometry, new THREE.MeshBasicMaterial({ color: colour }));
    dot.position.set(...p);
    witness.add(dot);
  }
}
world.add(witness);

// Fingertip trails of the run.
const trails = new THREE.Group();
const trailLines = motion
  ? scene.fingers.map((finger, f) => {
      const line = new THREE.Line(
        new THREE.BufferGeometry().setFromPoints(motion.tips.map((tips) => new THREE.Vector3(...tips[f]))),
        new THREE.LineBasicMaterial({ color: FINGER_COLOURS[f % FINGER_COLOURS.length] }),
      );
      line.frustumCulled = false;
      trails.add(line);
      return line;
    })
  : [];
world.add(trails);

/** Moves every body to the given world poses. */
function showBodyPoses(poses) {
  poses.forEach((pose, b) => setPose(bodies[b], pose));
  world.updateMatrixWorld(true);
}

// Grid, world axes and camera sized to the hand, its objects and its fingertip trails.
const box = new THREE.Box3();
function handBounds() {
  world.updateMatrixWorld(true);
  box.makeEmpty();
  meshes.forEach((mesh) => box.expandByObject(mesh));
  for (const { group } of objects) {
    box.expandByObject(group);
  }
  box.expandByObject(trails);
  if (box.isEmpty()) {
    box.setFromCenterAndSize(new THREE.Vector3(), new THREE.Vector3(0.1, 0.1, 0.1));
  }
  return box.getBoundingSphere(new THREE.Sphere());
}
const state = { posture: scene.posture.slice(), sample: 0, playing: false, speed: 1, errors: [] };
showBodyPoses(motion ? motion.body_poses[0] : bodyPoses(tree, state.posture));
const bounds = handBounds();
const gridSize = Math.max(0.05, Math.ceil((4 * bounds.radius) / 0.05) * 0.05);
const grid = new THREE.GridHelper(gridSize, Math.round(gridSize / 0.01), 0xb0b0b0, 0xd8d8d8);
grid.rotation.x = Math.PI / 2;
grid.position.z = bounds.center.z - bounds.radius;
const worldAxes = new THREE.AxesHelper(bounds.radius);
world.add(grid, worldAxes);
const viewDirection = new THREE.Vector3(1.0, -1.6, 0.9).normalize();
const distance = bounds.radius / Math.sin(THREE.MathUtils.degToRad(camera.fov / 2)) * 1.05;
camera.position.copy(bounds.center).addScaledVector(viewDirection, distance);
controls.target.copy(bounds.center);
controls.update();

// Force arrows: the largest force of the run is drawn 0.6 × the scene's radius long.
const forceScale = largestForce > 0 ? (0.6 * bounds.radius) / largestForce : 0;
const forceArrowColour = 0xb000b0;

// Gravity: an arrow beside the scene.
const gravityArrow = new THREE.Group();
if (scene.gravity && Math.hypot(...scene.gravity) > 0) {
  const direction = new THREE.Vector3(...scene.gravity).normalize();
  const origin = bounds.center.clone().addScaledVector(new THREE.Vector3(1, 1, 0).normalize(), 1.1 * bounds.radius).addScaledVector(direction, -0.25 * bounds.radius);
  gravityArrow.add(new THREE.ArrowHelper(direction, origin, 0.5 * bounds.radius, 0x303030, 0.08 * bounds.radius, 0.04 * bounds.radius));
  const element = document.createElement('div');
  element.className = 'tip-label';
  element.textContent = `g = ${Math.hypot(...scene.gravity).toFixed(2)} m/s²`;
  const label = new CSS2DObject(element);
  label.position.copy(origin);
  gravityArrow.add(label);
  tipLabels.push(label);
}
world.add(gravityArrow);

function render() {
  controls.update();
  renderer.render(world, camera);
  labels.render(world, camera);
}

function resize() {
  const { clientWidth: width, clientHeight: height } = container;
  renderer.setSize(width, height);
  labels.setSize(width, height);
  camera.aspect = width / height;
  camera.updateProjectionMatrix();
  render();
}
window.addEventListener('resize', resize);

// Display toggles.
function toggle(id, objectsToShow) {
  const input = document.getElementById(id);
  const apply = () => {
    objectsToShow.forEach((o) => {
      o.visible = input.checked;
    });
    render();
  };
  input.addEventListener('change', apply);
  apply();
}
document.getElementById('show-visual').checked = visualMeshes.length > 0;
document.getElementById('show-visual').disabled = visualMeshes.length === 0;
document.getElementById('show-collision').checked = visualMeshes.length === 0;
toggle('show-visual', visualMeshes);
toggle('show-collision', collisionMeshes);
toggle('show-frames', frameAxes);
toggle('show-axes', jointAxes);
toggle('show-trails', [trails]);
toggle('show-grid', [grid, worldAxes, gravityArrow]);
toggle('show-forces', objects.map((o) => o.arrows));
const labelInput = document.getElementById('show-labels');
labelInput.addEventListener('change', () => {
  tipLabels.forEach((label) => {
    label.element.hidden = !labelInput.checked;
  });
  render();
});

// Coordinate sliders (model view): the exported tree's FK at the slider values.
const sliders = tree.coordinates.map((coordinate, i) => {
  const row = document.createElement('label');
  row.className = 'slider';
  const name = document.createElement('span');
  name.textContent = coordinate.name;
  const input = document.createElement('input');
  Object.assign(input, { type: 'range', min: coordinate.lower, max: coordinate.upper, step: 'any' });
  input.value = state.posture[i];
  input.dataset.coordinate = coordinate.name;
  const value = document.createElement('output');
  row.append(name, input, value);
  document.getElementById('sliders').append(row);
  const show = () => {
    const v = Number(input.value);
    value.textContent = coordinate.revolute ? `${THREE.MathUtils.radToDeg(v).toFixed(1)}°` : `${(1000 * v).toFixed(1)} mm`;
  };
  input.addEventListener('input', () => {
    state.posture[i] = Number(input.value);
    show();
    showBodyPoses(bodyPoses(tree, state.posture));
    render();
  });
  show();
  return input;
});
if (motion) {
  document.getElementById('coordinates').hidden = true;
}

// The objects panel and the contact colours at a sample.
const objectList = document.getElementById('object-list');
document.getElementById('objects').hidden = objects.length === 0;
const objectItems = objects.map(({ object }) => {
  const item = document.createElement('li');
  objectList.append(item);
  item.dataset.object = object.name;
  return item;
});
function showContacts(sample) {
  objects.forEach(({ object, group, material, points, arrows }, k) => {
    if (object.poses.length) {
      setPose(group, object.poses[Math.min(sample, object.poses.length - 1)]);
    }
    const contact = contactAt(object, sample);
    const colour = contactColour(contact.fingers.length);
    material.color.setHex(colour);
    material.emissive.setHex(colour);
    points.clear();
    arrows.children.forEach((arrow) => arrow.dispose());
    arrows.clear();
    contact.points.forEach((p, i) => {
      const dot = new THREE.Mesh(contactPointGeometry, contactPointMaterial);
      dot.position.set(...p);
      points.add(dot);
      const force = contact.forces[i];
      const length = force ? forceScale * Math.hypot(...force) : 0;
      if (length > 1e-4) {
        // From the contact point along the force on the object, drawn over the geometry.
        const head = Math.min(0.3 * length, 0.006);
        const arrow = new THREE.ArrowHelper(new THREE.Vector3(...force).normalize(), new THREE.Vector3(...p), length, forceArrowColour, head, 0.5 * head);
        arrow.traverse((part) => {
          if (part.material) {
            part.material.depthTest = false;
          }
          part.renderOrder = 10;
        });
        arrows.add(arrow);
      }
    });
    const bodies = [...contact.fingers, ...(contact.other_bodies ?? [])];
    const touching = bodies.length ? bodies.join(', ') : 'no contact';
    const pushing = contact.forces.filter((f) => Math.hypot(...f) > 0);
    const forces = pushing.length ? `; ${pushing.reduce((sum, f) => sum + Math.hypot(...f), 0).toFixed(2)} N from ${pushing.length} links` : '';
    objectItems[k].textContent = `${object.name}: ${touching}${forces}`;
  });
  world.updateMatrixWorld(true);
}
if (largestForce > 0) {
  const legend = document.getElementById('force-legend');
  legend.hidden = false;
  legend.textContent = `force arrows: 1 N = ${(1000 * forceScale).toFixed(1)} mm`;
}

// The witness list.
const witnessList = document.getElementById('witness-list');
document.getElementById('witness').hidden = scene.witness_pairs.length === 0;
for (const pair of scene.witness_pairs) {
  const item = document.createElement('li');
  item.textContent = `${pair.label}: ${pair.distance_mm.toFixed(3)} mm${pair.colliding ? ' (colliding)' : ''}`;
  witnessList.append(item);
}

// The run player: time slider, play/pause, speed, trails and plots.
const timeInput = document.getElementById('time');
const plots = document.getElementById('plots');
function showSample(sample) {
  state.sample = sample;
  showBodyPoses(motion.body_poses[sample]);
  trailLines.forEach((line) => line.geometry.setDrawRange(0, sample + 1));
  timeInput.value = sample;
  document.getElementById('time-label').textContent = `t = ${motion.time[sample].toFixed(3)} s`;
  showContacts(sample);
  drawPlots(plots, motion, tree.coordinates, sample);
  render();
}
if (motion) {
  document.getElementById('player').hidden = false;
  plots.hidden = false;
  plots.width = plots.clientWidth;
  plots.height = plots.clientHeight;
  timeInput.max = motion.time.length - 1;
  timeInput.addEventListener('input', () => {
    state.playing = false;
    showSample(Number(timeInput.value));
  });
  const playButton = document.getElementById('play');
  document.getElementById('speed').addEventListener('change', (event) => {
    state.speed = Number(event.target.value);
  });
  let clock = null;
  const step = (now) => {
    if (!state.playing) {
      playButton.textContent = 'play';
      return;
    }
    const elapsed = clock === null ? 0 : ((now - clock) / 1000) * state.speed;
    clock = now;
    const t = motion.time[state.sample] + elapsed;
    let sample = state.sample;
    while (sample + 1 < motion.time.length && motion.time[sample + 1] <= t) {
      sample += 1;
    }
    showSample(sample);
    if (sample + 1 >= motion.time.length) {
      state.playing = false;
    }
    requestAnimationFrame(step);
  };
  playButton.addEventListener('click', () => {
    state.playing = !state.playing;
    if (state.playing) {
      if (state.sample + 1 >= motion.time.length) {
        state.sample = 0;
      }
      clock = null;
      playButton.textContent = 'pause';
      requestAnimationFrame(step);
    }
  });
}

/** Id of object k in the id buffer (body ids are body index + 1). */
const OBJECT_ID = 0xf000;

/**
 * The id of each pixel of a flat render with the helpers hidden: body index
 * + 1 for the hand (hidden unless `withHand`), OBJECT_ID + k for object k
 * when `withObjects` (else the objects are hidden), 0 for the background.
 * Rows top to bottom.
 */
function idBuffer({ withObjects = false, withHand = true } = {}) {
  const size = renderer.getDrawingBufferSize(new THREE.Vector2());
  const target = new THREE.WebGLRenderTarget(size.x, size.y);
  const flat = (id) => new THREE.MeshBasicMaterial({ color: new THREE.Color().setRGB((id % 256) / 255, Math.floor(id / 256) / 255, 0, THREE.LinearSRGBColorSpace) });
  const coloured = [...meshes.map((mesh) => [mesh, mesh.userData.id]), ...objects.flatMap((o, k) => o.parts.map((part) => [part, OBJECT_ID + k]))];
  const materials = coloured.map(([mesh, id]) => {
    const material = mesh.material;
    mesh.material = flat(id);
    return material;
  });
  const hidden = [grid, worldAxes, gravityArrow, ...frameAxes, ...jointAxes, ...tipMarkers, trails, witness, palmFrame, ...objects.flatMap((o) => [o.points, o.arrows])];
  if (!withObjects) {
    hidden.push(...objects.map((o) => o.group));
  }
  if (!withHand) {
    hidden.push(hand);
  }
  const visible = hidden.map((o) => o.visible);
  hidden.forEach((o) => {
    o.visible = false;
  });
  const background = world.background;
  world.background = new THREE.Color(0x000000);
  renderer.setRenderTarget(target);
  renderer.render(world, camera);
  const pixels = new Uint8Array(4 * size.x * size.y);
  renderer.readRenderTargetPixels(target, 0, 0, size.x, size.y, pixels);
  renderer.setRenderTarget(null);
  world.background = background;
  hidden.forEach((o, k) => {
    o.visible = visible[k];
  });
  coloured.forEach(([mesh], k) => {
    mesh.material.dispose();
    mesh.material = materials[k];
  });
  target.dispose();
  render();
  const ids = new Array(size.x * size.y);
  for (let row = 0; row < size.y; row++) {
    for (let x = 0; x < size.x; x++) {
      const source = 4 * ((size.y - 1 - row) * size.x + x);
      ids[row * size.x + x] = pixels[source] + 256 * pixels[source + 1];
    }
  }
  return { width: size.x, height: size.y, ids, objectId: OBJECT_ID };
}

/** Pixel coordinates (drawing-buffer pixels, top-left origin) of world points. */
function project(points) {
  const size = renderer.getDrawingBufferSize(new THREE.Vector2());
  return points.map((p) => {
    const v = new THREE.Vector3(...p).project(camera);
    return [((v.x + 1) / 2) * size.x, ((1 - v.y) / 2) * size.y];
  });
}

/** The world pose (12 numbers) of every named frame as shown. */
function shownFramePoses() {
  const poses = bodies.map((body) => {
    const e = body.matrix.elements;
    return [e[0], e[4], e[8], e[12], e[1], e[5], e[9], e[13], e[2], e[6], e[10], e[14]];
  });
  return framePoses(tree, poses);
}

window.addEventListener('error', (event) => state.errors.push(String(event.message)));
resize();
if (motion) {
  showSample(0);
} else {
  showContacts(0);
}
window.dexhandView = {
  ready: true,
  state,
  sliders,
  render,
  idBuffer,
  project,
  framePoses: shownFramePoses,
  objectColours: () => objects.map(({ material }) => material.color.getHex()),
  forceArrows: () => objects.map(({ arrows }) => arrows.children.length),
  objectOrigins: () => objects.map(({ group }) => new THREE.Vector3().setFromMatrixPosition(group.matrixWorld).toArray()),
  contactFingers: () => objects.map(({ object }) => contactAt(object, state.sample).fingers),
};
