// A BVH written by `magdot export --format bvh`, read by three.js's own
// BVHLoader and checked against the skeleton CSV it came from (the
// recorder's t_s,body,segment,x_mm,y_mm,z_mm,qw,qx,qy,qz): the same frames
// and bones, each bone's rotation in its parent and its pose in the root
// as the CSV gives them.
//
//   node check_bvh.mjs FILE.bvh SKELETON.csv MAX_DEG MAX_MM
//
// Prints one line of figures; exits 1 with the first mismatch.
import { readFileSync } from 'node:fs';
import { Quaternion, Vector3 } from 'three';
import { BVHLoader } from 'three/examples/jsm/loaders/BVHLoader.js';

const [bvhPath, csvPath, maxDegArg, maxMmArg] = process.argv.slice(2);
const maxDeg = Number(maxDegArg), maxMm = Number(maxMmArg);
const die = (msg) => { console.error(`check_bvh: ${msg}`); process.exit(1); };

const { skeleton, clip } = new BVHLoader().parse(readFileSync(bvhPath, 'utf8'));

// The CSV, frame by frame: segment -> {p, q}.
const frames = [];
let lastT = null;
for (const line of readFileSync(csvPath, 'utf8').split('\n').slice(1)) {
  if (!line || line.startsWith('#')) continue;
  const f = line.split(',');
  if (f[0] !== lastT) frames.push(new Map()), lastT = f[0];
  const [x, y, z, qw, qx, qy, qz] = f.slice(3).map(Number);
  frames.at(-1).set(f[2], { p: new Vector3(x, y, z), q: new Quaternion(qx, qy, qz, qw).normalize() });
}

const tracks = new Map(clip.tracks.map((t) => [t.name, t]));
// End Sites are bones too, without tracks.
const bones = skeleton.bones.filter((b) => tracks.has(`${b.name}.quaternion`));
if (bones.length !== frames[0].size) die(`${bones.length} bones, the CSV has ${frames[0].size} segments`);
const nFrames = tracks.get(`${bones[0].name}.quaternion`).times.length;
if (nFrames !== frames.length) die(`${nFrames} frames, the CSV has ${frames.length}`);

// The angle of a⁻¹b, by atan2: acos near 1 would lose it (the tracks are float32).
const angleDeg = (a, b) => {
  const d = a.clone().invert().multiply(b);
  return 2 * Math.atan2(Math.hypot(d.x, d.y, d.z), Math.abs(d.w)) * 180 / Math.PI;
};
let worstLocal = 0, worstWorld = 0, worstMm = 0;
for (let i = 0; i < nFrames; ++i) {
  const world = new Map();
  for (const bone of bones) {  // parents before children, as the file lists them
    const qv = tracks.get(`${bone.name}.quaternion`).values, pv = tracks.get(`${bone.name}.position`).values;
    const q = new Quaternion(qv[4 * i], qv[4 * i + 1], qv[4 * i + 2], qv[4 * i + 3]);
    const p = new Vector3(pv[3 * i], pv[3 * i + 1], pv[3 * i + 2]);
    const want = frames[i].get(bone.name);
    if (!want) die(`frame ${i}: the CSV has no segment ${bone.name}`);
    const parent = bone.parent && bone.parent.isBone ? bone.parent.name : null;
    let w;
    if (parent) {
      const pw = world.get(parent);
      w = { p: p.clone().applyQuaternion(pw.q).add(pw.p), q: pw.q.clone().multiply(q) };
      const pc = frames[i].get(parent);
      const local = pc.q.clone().invert().multiply(want.q);
      worstLocal = Math.max(worstLocal, angleDeg(local, q));
    } else {
      w = { p, q };
      worstLocal = Math.max(worstLocal, angleDeg(want.q, q));
    }
    world.set(bone.name, w);
    worstWorld = Math.max(worstWorld, angleDeg(want.q, w.q));
    worstMm = Math.max(worstMm, want.p.distanceTo(w.p));
  }
}
console.log(`check_bvh: ${nFrames} frames, ${bones.length} bones, frame time ${(clip.duration / (nFrames - 1)).toFixed(6)} s; ` +
  `worst joint rotation ${worstLocal.toExponential(2)} deg, segment rotation ${worstWorld.toExponential(2)} deg, ` +
  `position ${worstMm.toExponential(2)} mm`);
if (worstLocal > maxDeg || worstWorld > maxDeg) die(`a rotation is ${Math.max(worstLocal, worstWorld)} deg off (limit ${maxDeg})`);
if (worstMm > maxMm) die(`a position is ${worstMm} mm off (limit ${maxMm})`);
