// The page of `magdot view` (docs/view.md): the body in 3D from the
// skeleton messages, the angle traces of one joint with ±σ, every
// service's status; a time slider over a recording in playback. Its state
// is window.magdotView, for people at the console and for the tests.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/OrbitControls.js';

const QUALITY_DOUBTFUL = 1 | 2 | 8, QUALITY_RESTARTED = 4;  // docs/tracking.md
const TRACE_SECONDS = 10, MAX_TRACE_ROWS = 4000, STALE_S = 3;
const COLOUR = { ok: 0x55c46a, restart: 0xe3c04d, flag: 0xff6b5b, none: 0x7d8794 };

const state = {
  mode: null, body: null, frames: 0, last: null, statuses: {}, traces: {}, selected: null,
  recording: null, index: 0, errors: [],
};
window.magdotView = state;

// ---- the scene: metres, z up as the body's frame ----
const host = document.getElementById('scene');
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio);
host.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x14181f);
const camera = new THREE.PerspectiveCamera(45, 1, 0.01, 50);
camera.up.set(0, 0, 1);
camera.position.set(2.2, 1.4, 1.0);
const controls = new OrbitControls(camera, renderer.domElement);
controls.target.set(0, 0, 0.1);
controls.update();
scene.add(new THREE.HemisphereLight(0xffffff, 0x334455, 2.2));
const sun = new THREE.DirectionalLight(0xffffff, 1.5);
sun.position.set(2, 3, 4);
scene.add(sun);
const grid = new THREE.GridHelper(4, 20, 0x3a4654, 0x262e38);
grid.rotation.x = Math.PI / 2;
grid.position.z = -0.95;
scene.add(grid);
const world = new THREE.Group();
world.scale.setScalar(0.001);  // the messages are in mm
scene.add(world);

const segments = {}, units = {}, joints = {};  // id -> Object3D
const boneMaterial = new THREE.MeshStandardMaterial({ color: 0xb8c4d0, roughness: 0.6 });
const unitMaterial = new THREE.MeshStandardMaterial({ color: 0x4c8ed9, roughness: 0.4 });
const pickables = [];

function resize() {
  const w = host.clientWidth || 800, h = host.clientHeight || 600;
  renderer.setSize(w, h);
  camera.aspect = w / h;
  camera.updateProjectionMatrix();
}
window.addEventListener('resize', resize);
resize();

function buildBody(body) {
  state.body = body;
  for (const s of body.segments) {
    const g = new THREE.Group();
    g.name = s.id;
    for (const b of s.bones) {
      const v = new THREE.Vector3(...b), len = v.length();
      if (len < 1e-6) continue;
      const bone = new THREE.Mesh(new THREE.CylinderGeometry(12, 12, len, 12), boneMaterial);
      bone.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), v.clone().normalize());
      bone.position.copy(v.clone().multiplyScalar(0.5));
      g.add(bone);
    }
    if (s.bones.length === 0) g.add(new THREE.Mesh(new THREE.SphereGeometry(25, 16, 12), boneMaterial));
    if (s.joint) {
      const j = new THREE.Mesh(new THREE.SphereGeometry(22, 16, 12), new THREE.MeshStandardMaterial({ color: COLOUR.none }));
      j.userData.joint = s.joint;
      g.add(j);
      joints[s.joint] = j;
      pickables.push(j);
    }
    world.add(g);
    segments[s.id] = g;
  }
  for (const u of body.units) {
    const m = new THREE.Mesh(new THREE.BoxGeometry(30, 30, 12), unitMaterial);
    m.name = u;
    m.visible = false;
    world.add(m);
    units[u] = m;
  }
  const select = document.getElementById('joint');
  select.innerHTML = '';
  for (const j of body.joints) select.add(new Option(j.id, j.id));
  state.selected = body.joints.length ? body.joints[0].id : null;
  select.onchange = () => { state.selected = select.value; drawTrace(); };
}

function place(obj, p) {
  obj.position.set(p[0], p[1], p[2]);
  obj.quaternion.set(p[4], p[5], p[6], p[3]);  // w, x, y, z in the message
}

function showSkeleton(k) {
  for (const [id, p] of Object.entries(k.segments)) if (segments[id]) place(segments[id], p);
  for (const [id, p] of Object.entries(k.units)) if (units[id]) place(units[id], p), (units[id].visible = true);
  for (const [id, j] of Object.entries(k.joints)) {
    if (!joints[id]) continue;
    const c = !j.known ? COLOUR.none : j.quality & QUALITY_DOUBTFUL ? COLOUR.flag : j.quality & QUALITY_RESTARTED ? COLOUR.restart : COLOUR.ok;
    joints[id].material.color.setHex(c);
  }
  state.last = k;
  ++state.frames;
  document.getElementById('clock').textContent = `t = ${(k.stamp_ns * 1e-9).toFixed(2)} s, skeleton ${k.seq}`;
}

// The poses drawn: each segment's world matrix, back in mm and w, x, y, z.
state.poses = () => {
  world.updateMatrixWorld(true);
  const out = { stamp_ns: state.last ? state.last.stamp_ns : null, segments: {} };
  const p = new THREE.Vector3(), q = new THREE.Quaternion(), s = new THREE.Vector3();
  for (const [id, g] of Object.entries(segments)) {
    g.matrixWorld.decompose(p, q, s);
    out.segments[id] = [p.x * 1000, p.y * 1000, p.z * 1000, q.w, q.x, q.y, q.z];
  }
  return out;
};

// ---- traces ----
function addAngles(rows) {
  for (const [t, joint, theta, phi, st, sp, quality] of rows) {
    const tr = (state.traces[joint] ||= []);
    tr.push({ t, theta, phi, st, sp, quality });
    if (tr.length > MAX_TRACE_ROWS) tr.splice(0, tr.length - MAX_TRACE_ROWS);
  }
}

function drawTrace() {
  const c = document.getElementById('trace'), g = c.getContext('2d');
  g.clearRect(0, 0, c.width, c.height);
  const rows = (state.traces[state.selected] || []);
  if (!rows.length) return;
  const t1 = rows[rows.length - 1].t, t0 = t1 - TRACE_SECONDS;
  const shown = rows.filter((r) => r.t >= t0);
  let lo = Infinity, hi = -Infinity;
  for (const r of shown) for (const [v, s] of [[r.theta, r.st], [r.phi, r.sp]]) {
    if (v === null) continue;
    lo = Math.min(lo, v - (s || 0)), hi = Math.max(hi, v + (s || 0));
  }
  if (!(hi > lo)) hi = lo + 1;
  const pad = 28, x = (t) => pad + (t - t0) / TRACE_SECONDS * (c.width - pad - 6), y = (v) => c.height - 16 - (v - lo) / (hi - lo) * (c.height - 26);
  g.strokeStyle = '#2b333d';
  g.fillStyle = '#8fa3b8';
  g.font = '10px sans-serif';
  for (let k = 0; k <= 4; ++k) {
    const v = lo + (hi - lo) * k / 4;
    g.beginPath(); g.moveTo(pad, y(v)); g.lineTo(c.width - 6, y(v)); g.stroke();
    g.fillText(v.toFixed(0), 2, y(v) + 3);
  }
  for (const [key, sig, line, band] of [['theta', 'st', '#6fa8ff', 'rgba(111,168,255,0.25)'], ['phi', 'sp', '#ffb86b', 'rgba(255,184,107,0.25)']]) {
    const pts = shown.filter((r) => r[key] !== null);
    if (!pts.length) continue;
    g.fillStyle = band;
    g.beginPath();
    pts.forEach((r, i) => (i ? g.lineTo : g.moveTo).call(g, x(r.t), y(r[key] + (r[sig] || 0))));
    for (let i = pts.length - 1; i >= 0; --i) g.lineTo(x(pts[i].t), y(pts[i][key] - (pts[i][sig] || 0)));
    g.closePath(); g.fill();
    g.strokeStyle = line;
    g.beginPath();
    pts.forEach((r, i) => (i ? g.lineTo : g.moveTo).call(g, x(r.t), y(r[key])));
    g.stroke();
    g.fillStyle = '#ff6b5b';
    for (const r of pts) if (r.quality & QUALITY_DOUBTFUL) g.fillRect(x(r.t) - 1.5, y(r[key]) - 1.5, 3, 3);
  }
}

// ---- status ----
function showStatus(s) {
  state.statuses[s.service] = { ...s, seen: performance.now() };
  const body = document.querySelector('#status tbody');
  body.innerHTML = '';
  for (const name of Object.keys(state.statuses).sort()) {
    const v = state.statuses[name], tr = body.insertRow();
    tr.dataset.service = name;
    const stale = v.age_s > STALE_S || performance.now() - v.seen > STALE_S * 1000;
    tr.className = stale ? 'stale' : v.lost + v.dropped > 0 ? 'loss' : '';
    for (const x of [name, v.rate_hz === null ? '–' : v.rate_hz.toFixed(1), v.received, v.published, v.dropped, v.refused, v.lost]) tr.insertCell().textContent = x;
    if (v.last_error) tr.title = v.last_error;
  }
}

// ---- playback ----
function startPlayback(frames) {
  state.recording = frames;
  document.getElementById('playback').hidden = false;
  const slider = document.getElementById('slider');
  slider.max = String(frames.length - 1);
  slider.oninput = () => state.seek(Number(slider.value));
  let timer = null;
  document.getElementById('play').onclick = (e) => {
    if (timer) { clearInterval(timer); timer = null; e.target.textContent = 'play'; return; }
    e.target.textContent = 'pause';
    timer = setInterval(() => state.seek((state.index + 1) % frames.length), 20);
  };
  state.seek(0);
}

state.seek = (i) => {
  if (!state.recording) return false;
  state.index = Math.max(0, Math.min(state.recording.length - 1, i));
  const k = state.recording[state.index];
  showSkeleton(k);
  document.getElementById('slider').value = String(state.index);
  document.getElementById('frame').textContent = `${state.index + 1} / ${state.recording.length}`;
  return true;
};

// ---- the socket ----
function connect() {
  const ws = new WebSocket(`ws://${location.host}/ws`);
  ws.onmessage = (e) => {
    const m = JSON.parse(e.data);
    if (m.type === 'body') { buildBody(m); state.mode = m.mode; document.getElementById('mode').textContent = m.mode; }
    else if (m.type === 'skeleton') showSkeleton(m);
    else if (m.type === 'angles') addAngles(m.rows);
    else if (m.type === 'status') showStatus(m);
    else if (m.type === 'recording') startPlayback(m.frames);
  };
  ws.onclose = () => { state.connected = false; setTimeout(connect, 1000); };
  ws.onopen = () => { state.connected = true; };
}
connect();

renderer.domElement.addEventListener('click', (e) => {
  const r = renderer.domElement.getBoundingClientRect();
  const ray = new THREE.Raycaster();
  ray.setFromCamera(new THREE.Vector2(((e.clientX - r.left) / r.width) * 2 - 1, -((e.clientY - r.top) / r.height) * 2 + 1), camera);
  const hit = ray.intersectObjects(pickables)[0];
  if (hit) { state.selected = hit.object.userData.joint; document.getElementById('joint').value = state.selected; drawTrace(); }
});

let lastTrace = 0;
renderer.setAnimationLoop((now) => {
  renderer.render(scene, camera);
  if (now - lastTrace > 100) { drawTrace(); lastTrace = now; }
});
