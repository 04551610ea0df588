// An MCAP file written by `magdot echo --format mcap`, read by Foxglove's
// own readers: @mcap/core for the records (the stream reader, every record
// in file order; the indexed reader, the summary and its CRC) and
// @foxglove/rosmsg2-serialization for the CDR, decoded by each channel's
// ros2msg schema (@foxglove/rosmsg parses it). It checks the file's order
// and numbering, then writes what it decoded as CSV under OUT_DIR for the
// test to compare with the recorders' own files:
//   raw.csv (SPEC §4 raw recording), angles.csv (t_s,joint,theta_deg,phi_deg),
//   skeleton.csv (as `magdot echo magdot/skeleton`), joint_states.csv,
//   tf.csv, tf_static.csv, robot_description.urdf (as cyclone_ros2_peer).
//
//   node check_mcap.mjs FILE.mcap OUT_DIR
//
// With OUT_DIR "--dump", it writes every decoded message to standard output
// instead, one line each: TOPIC JSON (bigints as numbers, arrays as lists).
//
// Prints one line per channel; exits 1 with the first fault.
import { readFileSync, writeFileSync } from 'node:fs';
import { McapIndexedReader, McapStreamReader } from '@mcap/core';
import { parse } from '@foxglove/rosmsg';
import { MessageReader } from '@foxglove/rosmsg2-serialization';

const [path, outDir] = process.argv.slice(2);
const dump = outDir === '--dump';
const die = (msg) => { console.error(`check_mcap: ${msg}`); process.exit(1); };
const bytes = new Uint8Array(readFileSync(path));

// The summary, through the indexed reader (it checks the summary's CRC).
const indexed = await McapIndexedReader.Initialize({
  readable: { size: async () => BigInt(bytes.length), read: async (o, n) => bytes.subarray(Number(o), Number(o + n)) },
});
if (indexed.header.profile !== 'ros2') die(`profile '${indexed.header.profile}', not ros2`);
const stats = indexed.statistics;
if (!stats) die('no Statistics record in the summary');

const stream = new McapStreamReader({ validateCrcs: true });
stream.append(bytes);
const schemas = new Map(), channels = new Map(), readers = new Map(), counts = new Map();
const out = { raw: [], angles: [], skeleton: [], joint_states: [], tf: [], tf_static: [] };
let urdf = null, lastLog = -1n, messages = 0n, dataEnd = false;
const f6 = (v) => v.toFixed(6), stamp = (t) => (BigInt(t.sec) * 1000000000n + BigInt(t.nanosec)).toString();
for (let r; (r = stream.nextRecord()) !== undefined;) {
  if (r.type === 'Schema' && !schemas.has(r.id)) schemas.set(r.id, r);
  if (r.type === 'DataEnd') dataEnd = true;
  // The summary repeats the schemas and channels: the first of each counts.
  if (r.type === 'Channel' && !channels.has(r.id)) {
    const s = schemas.get(r.schemaId);
    if (!s) die(`channel ${r.topic} before its schema`);
    if (s.encoding !== 'ros2msg' || r.messageEncoding !== 'cdr') die(`channel ${r.topic}: ${s.encoding}/${r.messageEncoding}`);
    channels.set(r.id, { ...r, schema: s.name });
    readers.set(r.id, new MessageReader(parse(new TextDecoder().decode(s.data), { ros2: true })));
    counts.set(r.id, 0);
  }
  if (r.type !== 'Message') continue;
  const ch = channels.get(r.channelId);
  if (!ch) die(`a message of channel ${r.channelId} before the channel`);
  if (r.logTime < lastLog) die(`${ch.topic} message ${r.sequence}: log time goes back`);
  lastLog = r.logTime;
  if (r.sequence !== counts.get(r.channelId)) die(`${ch.topic}: message ${r.sequence} where ${counts.get(r.channelId)} was due`);
  counts.set(r.channelId, counts.get(r.channelId) + 1);
  ++messages;
  const reader = readers.get(r.channelId);
  const m = reader.readMessage(r.data);
  if (reader.lastReadHadTrailingBytes()) die(`${ch.topic} message ${r.sequence}: bytes left after its ${ch.schema}`);
  if (dump) {
    console.log(`${ch.topic} ${JSON.stringify(m, (k, v) => typeof v === 'bigint' ? Number(v) : ArrayBuffer.isView(v) ? Array.from(v) : v)}`);
    continue;
  }
  switch (ch.topic) {
    case 'magdot/raw':
      if (BigInt(m.stamp_ns) !== r.publishTime) die(`magdot/raw message ${r.sequence}: publish time is not its stamp`);
      for (const s of m.readings)
        out.raw.push(`${(Number(m.stamp_ns) * 1e-9).toFixed(6)},${m.unit},${s.sensor},${s.bx_ut},${s.by_ut},${s.bz_ut},${s.temp_c}`);
      break;
    case 'magdot/joint_angles':
      out.angles.push(`${(Number(m.stamp_ns) * 1e-9).toFixed(6)},${m.joint},${m.theta_deg},${m.dof === 2 ? m.phi_deg : ''}`);
      break;
    case 'magdot/skeleton':
      for (const s of m.segments)
        out.skeleton.push(`${(Number(m.stamp_ns) * 1e-9).toFixed(6)},${m.body},${s.segment},${Array.from(s.position_mm, (v) => v.toFixed(3)).join(',')},` +
          `${Array.from(s.orientation_wxyz, f6).join(',')}`);
      break;
    case '/joint_states':
      if (m.name.length !== m.position.length) die(`/joint_states message ${r.sequence}: names and positions differ`);
      m.name.forEach((n, i) => out.joint_states.push(`${stamp(m.header.stamp)},${n},${m.position[i]}`));
      break;
    case '/tf':
    case '/tf_static':
      for (const t of m.transforms) {
        const { translation: p, rotation: q } = t.transform;
        out[ch.topic.slice(1)].push(`${stamp(t.header.stamp)},${t.header.frame_id},${t.child_frame_id},${p.x},${p.y},${p.z},${q.x},${q.y},${q.z},${q.w}`);
      }
      break;
    case '/robot_description':
      urdf = m.data;
      break;
  }
}
if (!stream.done()) die('the stream reader did not reach a valid footer');
if (!dataEnd) die('no Data End record');
if (BigInt(stats.messageCount) !== messages) die(`Statistics count ${stats.messageCount} messages, the file holds ${messages}`);
for (const [id, n] of counts) {
  const want = stats.channelMessageCounts.get(id) ?? 0n;
  if (BigInt(want) !== BigInt(n)) die(`${channels.get(id).topic}: Statistics count ${want}, the file holds ${n}`);
  if (!dump) console.log(`check_mcap: ${channels.get(id).topic} (${channels.get(id).schema}): ${n} messages`);
}
const tf = 'stamp_ns,parent,child,x_m,y_m,z_m,qx,qy,qz,qw';
const files = {
  raw: 't_s,unit,sensor,bx_uT,by_uT,bz_uT,temp_C', angles: 't_s,joint,theta_deg,phi_deg',
  skeleton: 't_s,body,segment,x_mm,y_mm,z_mm,qw,qx,qy,qz', joint_states: 'stamp_ns,name,position_rad', tf, tf_static: tf,
};
if (dump) process.exit(0);
for (const [name, header] of Object.entries(files)) writeFileSync(`${outDir}/${name}.csv`, [header, ...out[name], ''].join('\n'));
if (urdf !== null) writeFileSync(`${outDir}/robot_description.urdf`, urdf);
console.log(`check_mcap: ${messages} messages in time order, ${channels.size} channels, summary as the file`);
