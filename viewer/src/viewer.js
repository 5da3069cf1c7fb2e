// tetherplan's plan viewer: draws the scene of the page data (bodies, cable, θ) with
// three.js and plays the plan's frames. Every pose, θ and cable contact comes computed from
// Rust; this file only interpolates between consecutive frames and draws.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const COLOURS = {
  arm: 0xe8731c,
  fixed: 0x9a9388,
  tool: 0x2bb24c,
  obstacle: 0x7d858f,
  cable: 0xd01cd0,
  clearance: 0xf3a6f3,
  touch: 0xff1a1a,
  b: 0x2f7bff,
  a: 0xc8d0da,
  balancer: 0x4a5563,
};
const SPEEDS = [0.05, 0.1, 0.25, 0.5, 1, 2];
const Y = new THREE.Vector3(0, 1, 0);
// Seconds the playback rests on the last frame before it starts again.
const END_HOLD_S = 1.0;

function floats(base64) {
  const bytes = Uint8Array.from(atob(base64), (c) => c.charCodeAt(0));
  return new Float32Array(bytes.buffer);
}

function setPose(object, p, offset = 0) {
  object.position.set(p[offset], p[offset + 1], p[offset + 2]);
  object.quaternion.set(p[offset + 3], p[offset + 4], p[offset + 5], p[offset + 6]);
}

function geometry(shape) {
  switch (shape.kind) {
    case 'box':
      return new THREE.BoxGeometry(shape.size[0], shape.size[1], shape.size[2]);
    case 'sphere':
      return new THREE.SphereGeometry(shape.radius, 24, 16);
    case 'cylinder':
      return new THREE.CylinderGeometry(shape.radius, shape.radius, shape.length, 32);
    case 'capsule':
      return new THREE.CapsuleGeometry(shape.radius, shape.length, 8, 24);
    case 'mesh': {
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.BufferAttribute(floats(shape.triangles), 3));
      g.computeVertexNormals();
      return g;
    }
    default:
      throw new Error(`unknown shape kind ${shape.kind}`);
  }
}

function material(colour) {
  return new THREE.MeshStandardMaterial({ color: colour, roughness: 0.55, metalness: 0.05 });
}

function buildBody(body, mat) {
  const group = new THREE.Group();
  group.name = body.name;
  for (const shape of body.shapes) {
    const mesh = new THREE.Mesh(geometry(shape), mat);
    setPose(mesh, shape.pose);
    group.add(mesh);
  }
  if (body.pose) setPose(group, body.pose);
  return group;
}

// A cylinder of unit length along y, stretched between two points by `stretch`.
function rod(radius, colour) {
  return new THREE.Mesh(new THREE.CylinderGeometry(radius, radius, 1, 16), material(colour));
}

function stretch(mesh, from, to) {
  const d = new THREE.Vector3().subVectors(to, from);
  const length = d.length();
  mesh.visible = length > 1e-6;
  if (!mesh.visible) return;
  mesh.position.copy(from).addScaledVector(d, 0.5);
  mesh.quaternion.setFromUnitVectors(Y, d.divideScalar(length));
  mesh.scale.set(1, length, 1);
}

// Index of the last frame at or before `t`, and the fraction to the next one.
function locate(times, t) {
  let lo = 0;
  let hi = times.length - 1;
  if (t >= times[hi]) return [hi, 0];
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (times[mid] <= t) lo = mid;
    else hi = mid;
  }
  const span = times[hi] - times[lo];
  return [lo, span > 0 ? Math.min(Math.max((t - times[lo]) / span, 0), 1) : 0];
}

function vec(array, offset) {
  return new THREE.Vector3(array[offset], array[offset + 1], array[offset + 2]);
}

export function start(data, state) {
  const frames = data.frames;
  const poses = floats(frames.poses);
  const cable = floats(frames.cable);
  const cableFloats = cable.length / frames.count;
  const moving = frames.moving;
  const start = frames.times[0];
  const end = frames.times[frames.count - 1];
  const $ = (id) => document.getElementById(id);

  const renderer = new THREE.WebGLRenderer({ antialias: true });
  renderer.setPixelRatio(window.devicePixelRatio);
  renderer.setSize(window.innerWidth, window.innerHeight);
  $('viewport').appendChild(renderer.domElement);

  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x1f252d);
  const sky = new THREE.HemisphereLight(0xffffff, 0x30343a, 1.6);
  sky.position.set(0, 0, 1);
  scene.add(sky);
  const sun = new THREE.DirectionalLight(0xffffff, 2.2);
  sun.position.set(2.5, -1.5, 4);
  scene.add(sun);

  const materials = {
    arm: material(COLOURS.arm),
    fixed: material(COLOURS.fixed),
    tool: material(COLOURS.tool),
    obstacle: material(COLOURS.obstacle),
  };
  const movingBodies = [];
  for (const body of data.bodies) {
    const group = buildBody(body, materials[body.role]);
    scene.add(group);
    if (body.moving !== null) movingBodies[body.moving] = group;
  }

  const anchor = new THREE.Vector3(...data.anchor);
  const balancer = new THREE.Mesh(new THREE.BoxGeometry(0.08, 0.08, 0.06), material(COLOURS.balancer));
  balancer.position.copy(anchor).add(new THREE.Vector3(0, 0, 0.03));
  scene.add(balancer);
  const cableRadius = Math.max(data.cable_radius, 0.002);
  const checkedCable = rod(cableRadius, COLOURS.cable);
  const clearanceCable = rod(cableRadius, COLOURS.clearance);
  scene.add(checkedCable, clearanceCable);
  // b = R·t_b (long) and the reference a (short), both from the connection point: θ is the
  // angle between them.
  const arrowB = new THREE.ArrowHelper(Y, anchor, 0.18, COLOURS.b, 0.045, 0.025);
  const arrowA = new THREE.ArrowHelper(Y, anchor, 0.1, COLOURS.a, 0.03, 0.018);
  scene.add(arrowB, arrowA);

  const camera = new THREE.PerspectiveCamera(40, window.innerWidth / window.innerHeight, 0.01, 50);
  camera.up.set(0, 0, 1);

  // HUD.
  $('title').textContent = data.title;
  const verdict = $('verdict');
  verdict.textContent = (data.constrained ? 'constrained' : 'unconstrained') + ' plan, ' +
    (data.certified ? 'certified' : 'not certified: ' + (data.failure || ''));
  verdict.className = data.certified ? 'ok' : 'bad';
  if (data.back_link) {
    $('back').href = data.back_link;
    $('back').hidden = false;
  }
  $('gauge-mark').style.left = `${(100 * data.threshold_deg) / 180}%`;
  const scrub = $('scrub');
  scrub.min = String(start);
  scrub.max = String(end);
  const speedSelect = $('speed');
  for (const s of SPEEDS) speedSelect.add(new Option(`${s}×`, String(s)));
  const wanted = (end - start) / 8;
  speedSelect.value = String(SPEEDS.filter((s) => s <= Math.max(wanted, SPEEDS[0])).pop());
  const play = $('play');

  const qa = new THREE.Quaternion();
  const qb = new THREE.Quaternion();
  function show(t) {
    const [i, f] = locate(frames.times, t);
    const j = Math.min(i + 1, frames.count - 1);
    for (let k = 0; k < moving; k++) {
      const a = (i * moving + k) * 7;
      const b = (j * moving + k) * 7;
      const body = movingBodies[k];
      body.position.set(
        poses[a] + (poses[b] - poses[a]) * f,
        poses[a + 1] + (poses[b + 1] - poses[a + 1]) * f,
        poses[a + 2] + (poses[b + 2] - poses[a + 2]) * f);
      qa.set(poses[a + 3], poses[a + 4], poses[a + 5], poses[a + 6]);
      qb.set(poses[b + 3], poses[b + 4], poses[b + 5], poses[b + 6]);
      body.quaternion.slerpQuaternions(qa, qb, f);
    }
    const ci = i * cableFloats;
    const cj = j * cableFloats;
    const connection = vec(cable, ci).lerp(vec(cable, cj), f);
    const checkedEnd = vec(cable, ci + 3).lerp(vec(cable, cj + 3), f);
    stretch(checkedCable, anchor, checkedEnd);
    stretch(clearanceCable, checkedEnd, connection);
    arrowB.position.copy(connection);
    arrowB.setDirection(vec(cable, ci + 6).lerp(vec(cable, cj + 6), f).normalize());
    arrowA.position.copy(connection);
    arrowA.setDirection(vec(cable, ci + 9).lerp(vec(cable, cj + 9), f).normalize());

    const nearest = f < 0.5 ? i : j;
    const contact = frames.contact[nearest];
    checkedCable.material.color.setHex(contact >= 0 ? COLOURS.touch : COLOURS.cable);
    const contactText = $('contact');
    contactText.textContent = contact >= 0
      ? `cable touched by ${frames.contact_names[contact]}`
      : 'cable: nothing touches it';
    contactText.className = contact >= 0 ? 'touch' : '';

    const theta = frames.theta_deg[i] + (frames.theta_deg[j] - frames.theta_deg[i]) * f;
    const over = theta > data.threshold_deg;
    $('gauge-bar').style.width = `${Math.min(100, (100 * theta) / 180)}%`;
    $('gauge-bar').className = over ? 'over' : '';
    const segment = data.segments[frames.segment[nearest]];
    const thetaText = $('theta');
    thetaText.textContent = `θ ${theta.toFixed(1)}° (threshold ${data.threshold_deg.toFixed(1)}°)` +
      (segment.held ? '' : ', tool resting');
    thetaText.className = over ? 'over' : '';
    $('segment').textContent = `segment ${frames.segment[nearest] + 1}/${data.segments.length}: ` +
      `${segment.name} (arm ${segment.arm}, ${segment.duration_s.toFixed(2)} s)` + (segment.certified ? '' : ` — ${segment.failure}`);
    $('time').textContent = `${(t - start).toFixed(2)} / ${(end - start).toFixed(2)} s`;
    scrub.value = String(t);
  }

  // Frame the robot, the tool and the balancer.
  show(start);
  const box = new THREE.Box3();
  for (const body of movingBodies) box.expandByObject(body);
  box.expandByPoint(anchor);
  const centre = box.getCenter(new THREE.Vector3());
  const size = box.getSize(new THREE.Vector3()).length();
  camera.position.copy(centre).add(new THREE.Vector3(1.0, -0.5, 0.45).normalize().multiplyScalar(size * 1.15));
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.target.copy(centre);
  controls.update();

  // Playback; `#t=SECONDS` in the URL starts paused at that time.
  let time = start;
  let playing = true;
  const hash = /t=([0-9.]+)/.exec(window.location.hash);
  if (hash) {
    time = Math.min(Math.max(start + Number(hash[1]), start), end);
    playing = false;
  }
  const setPlaying = (on) => {
    playing = on;
    play.textContent = on ? 'Pause' : 'Play';
  };
  setPlaying(playing);
  play.addEventListener('click', () => {
    if (!playing && time >= end) time = start;
    setPlaying(!playing);
  });
  scrub.addEventListener('input', () => {
    time = Number(scrub.value);
    setPlaying(false);
  });
  window.addEventListener('resize', () => {
    camera.aspect = window.innerWidth / window.innerHeight;
    camera.updateProjectionMatrix();
    renderer.setSize(window.innerWidth, window.innerHeight);
  });

  let last = performance.now();
  let clock = time;
  function tick(now) {
    const dt = Math.min((now - last) / 1000, 0.1);
    last = now;
    if (playing) {
      clock += dt * Number(speedSelect.value);
      if (clock > end + END_HOLD_S * Number(speedSelect.value)) clock = start;
      time = Math.min(clock, end);
    } else {
      clock = time;
    }
    show(time);
    controls.update();
    renderer.render(scene, camera);
    state.frames += 1;
    requestAnimationFrame(tick);
  }
  state.ready = true;
  requestAnimationFrame(tick);
}
