// The MCAP export read back by an independent reader: the MCAP TypeScript library (@mcap/core, npm) under
// Node, with fzstd and lz4js for the chunks and the official Foxglove JSON schemas (@foxglove/schemas) checked
// with ajv. Flies a short session, exports it with each compression and checks the summary and its indexes,
// every channel's schema, message counts against the session's frames and events, the decoded values against
// the session's, the byte-identical re-export, the attachment, and a truncated file read up to its last
// complete chunk. Usage: node read_mcap.mjs PAVTRAINER WORKDIR (ctest runs it; scripts/test.sh installs the
// packages with `npm ci` here first).
import { execFileSync } from "node:child_process";
import fs from "node:fs";
import path from "node:path";
import { createRequire } from "node:module";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { decompress as zstdDecompress } from "fzstd";
import Ajv from "ajv";

const require = createRequire(import.meta.url);
const lz4 = require("lz4js");
const foxgloveSchemas = require("@foxglove/schemas/jsonschema");

const [pavtrainer, workdir] = process.argv.slice(2);
if (!pavtrainer || !workdir) throw new Error("usage: node read_mcap.mjs PAVTRAINER WORKDIR");
fs.rmSync(workdir, { recursive: true, force: true });
fs.mkdirSync(workdir, { recursive: true });

let failures = 0;
function check(cond, what) {
  if (!cond) {
    failures++;
    console.error(`FAIL: ${what}`);
  }
}
function close(a, b, what) {
  check(a === b || Math.abs(a - b) <= 1e-12 * Math.max(1, Math.abs(b)), `${what}: ${a} != ${b}`);
}

// An independent CRC-32 (bit by bit, no table): what the data section's CRC must equal.
function crc32(bytes, crc = 0) {
  crc = ~crc >>> 0;
  for (const b of bytes) {
    crc ^= b;
    for (let k = 0; k < 8; k++) crc = crc & 1 ? (crc >>> 1) ^ 0xedb88320 : crc >>> 1;
  }
  return ~crc >>> 0;
}

const decompressHandlers = {
  zstd: (buf) => zstdDecompress(buf),
  lz4: (buf, size) => lz4.decompress(buf, Number(size)),
};

function readable(bytes) {
  return {
    size: async () => BigInt(bytes.length),
    read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
  };
}

const run = (args) => execFileSync(pavtrainer, args, { encoding: "utf8" });

// The head-on cube without the assist (it hits the cube: a collision event with an impact), with the force
// cue law (the haptics channel).
const session = path.join(workdir, "headon.json");
run(["fly", "--scenario", "paper-headon", "--no-assist", "--duration", "7", "--haptics", "force", "--record", session]);
const recorded = JSON.parse(fs.readFileSync(session, "utf8"));
const frames = recorded.frames;
const events = recorded.events;
const hz = recorded.header.rates.physics_hz;
const ns = (tick) => (BigInt(tick) * 1000000000n) / BigInt(hz);
check(events.some((e) => e.type === "collision"), "the session has a collision event");

const ajv = new Ajv({ strict: false, allErrors: false });
const officialValidators = {};
for (const [name, schema] of Object.entries(foxgloveSchemas)) officialValidators[schema.title] = ajv.compile(schema);

const perFrame = ["/tf", "/pose", "/assist/force", "/command/pilot", "/command/assist", "/command/total", "/frame", "/haptics/cue"];
const expectedSchema = {
  "/tf": "foxglove.FrameTransform",
  "/pose": "foxglove.PoseInFrame",
  "/scene": "foxglove.SceneUpdate",
  "/assist/force": "foxglove.SceneUpdate",
  "/command/pilot": "pavtrainer.Command",
  "/command/assist": "pavtrainer.Command",
  "/command/total": "pavtrainer.Command",
  "/frame": "pavtrainer.Frame",
  "/haptics/cue": "pavtrainer.HapticCue",
  "/events": "pavtrainer.Event",
  "/log": "foxglove.Log",
};

async function readAll(file, compression) {
  const bytes = new Uint8Array(fs.readFileSync(file));
  const reader = await McapIndexedReader.Initialize({ readable: readable(bytes), decompressHandlers });
  const what = `${compression}`;
  check(reader.chunkIndexes.length >= 2, `${what}: chunked (${reader.chunkIndexes.length} chunks)`);
  for (const ci of reader.chunkIndexes) {
    check(ci.compression === (compression === "none" ? "" : compression), `${what}: chunk compression ${ci.compression}`);
    check(ci.messageIndexOffsets.size > 0, `${what}: every chunk has message indexes`);
  }
  check(reader.summaryOffsetsByOpcode.size >= 4, `${what}: summary offsets (${reader.summaryOffsetsByOpcode.size})`);
  check(reader.statistics !== undefined, `${what}: statistics`);
  check(reader.footer.summaryCrc !== 0, `${what}: the summary has a CRC (checked by the reader)`);
  // The data section's CRC, from byte 0 to the Data End record, computed here.
  check(reader.dataSectionCrc === crc32(bytes.subarray(0, Number(reader.dataEndOffset))), `${what}: data section CRC`);

  const topicOf = new Map();
  for (const [id, ch] of reader.channelsById) {
    topicOf.set(id, ch.topic);
    const schema = reader.schemasById.get(ch.schemaId);
    check(ch.messageEncoding === "json" && schema.encoding === "jsonschema", `${what}: ${ch.topic} is json/jsonschema`);
    if (expectedSchema[ch.topic]) check(schema.name === expectedSchema[ch.topic], `${what}: ${ch.topic} schema ${schema.name}`);
  }
  for (const topic of Object.keys(expectedSchema))
    check([...topicOf.values()].includes(topic), `${what}: channel ${topic} present`);
  // Our own schemas compile, and our messages validate against them; Foxglove's against the official ones.
  const ownValidators = new Map();
  for (const [id, ch] of reader.channelsById) {
    const schema = reader.schemasById.get(ch.schemaId);
    ownValidators.set(id, ajv.compile(JSON.parse(new TextDecoder().decode(schema.data))));
  }

  const byTopic = {};
  let lastTime = -1n;
  let inOrder = true;
  for await (const m of reader.readMessages()) {
    const topic = topicOf.get(m.channelId);
    const msg = JSON.parse(new TextDecoder().decode(m.data));
    (byTopic[topic] ??= []).push({ logTime: m.logTime, msg });
    if (m.logTime < lastTime) inOrder = false;
    lastTime = m.logTime;
    const own = ownValidators.get(m.channelId);
    if (!own(msg)) check(false, `${what}: ${topic} message against its own schema: ${ajv.errorsText(own.errors)}`);
    const schemaName = reader.schemasById.get(reader.channelsById.get(m.channelId).schemaId).name;
    const official = officialValidators[schemaName];
    if (official && !official(msg))
      check(false, `${what}: ${topic} message against the official ${schemaName}: ${ajv.errorsText(official.errors)}`);
  }
  check(inOrder, `${what}: messages come back in log-time order`);
  for (const t of perFrame) check((byTopic[t] ?? []).length === frames.length, `${what}: ${t} has ${(byTopic[t] ?? []).length} messages, ${frames.length} frames`);
  check((byTopic["/scene"] ?? []).length === 1, `${what}: one static scene`);
  check((byTopic["/events"] ?? []).length === events.length, `${what}: ${events.length} events`);
  check((byTopic["/log"] ?? []).length === events.length, `${what}: a log line per event`);
  let total = 0n;
  for (const [id, n] of reader.statistics.channelMessageCounts) {
    total += n;
    check(Number(n) === (byTopic[topicOf.get(id)] ?? []).length, `${what}: statistics count of ${topicOf.get(id)}`);
  }
  check(total === reader.statistics.messageCount, `${what}: statistics message count`);

  // Values: every frame's pose, commands and force, against the session file.
  frames.forEach((f, i) => {
    const pose = byTopic["/pose"][i];
    check(pose.logTime === ns(f.tick), `${what}: /pose[${i}] log time`);
    const p = pose.msg.pose.position;
    close(p.x, f.position[0], `${what}: /pose[${i}].x`);
    close(p.y, f.position[1], `${what}: /pose[${i}].y`);
    close(p.z, f.position[2], `${what}: /pose[${i}].z`);
    const tf = byTopic["/tf"][i].msg;
    check(tf.parent_frame_id === "world" && tf.child_frame_id === "base_link", `${what}: /tf frames`);
    close(tf.translation.x, f.position[0], `${what}: /tf[${i}].x`);
    // yaw from the quaternion against the recorded attitude
    const q = tf.rotation;
    const yaw = Math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z));
    check(Math.abs(yaw - f.attitude_rpy[2]) < 1e-9, `${what}: /tf[${i}] yaw ${yaw} vs ${f.attitude_rpy[2]}`);
    for (const [topic, key] of [["/command/pilot", "pilot"], ["/command/assist", "avoidance"], ["/command/total", "total"]]) {
      const c = byTopic[topic][i].msg;
      for (const k of ["roll", "pitch", "yaw_rate", "thrust"]) close(c[k], f[key][k], `${what}: ${topic}[${i}].${k}`);
    }
    const fr = byTopic["/frame"][i].msg;
    check(fr.tick === f.tick, `${what}: /frame[${i}].tick`);
    close(fr.f_rep.x, f.f_rep[0], `${what}: /frame[${i}].f_rep.x`);
    check(fr.clearance === f.clearance, `${what}: /frame[${i}].clearance`);
    check(fr.in_contact === f.in_contact, `${what}: /frame[${i}].in_contact`);
    const cue = byTopic["/haptics/cue"][i].msg;
    close(cue.cue_pitch, f.extra["haptics.cue_pitch"], `${what}: /haptics/cue[${i}].cue_pitch`);
    const arrows = byTopic["/assist/force"][i].msg.entities[0].arrows;
    const fc = Math.hypot(...f.f_capped);
    check(arrows.length === (fc > 1e-9 ? 1 : 0), `${what}: /assist/force[${i}] has an arrow when the force is non-zero`);
    if (arrows.length) close(arrows[0].shaft_length + arrows[0].head_length, 0.25 * fc, `${what}: arrow length`);
  });
  events.forEach((e, i) => {
    const m = byTopic["/events"][i];
    check(m.msg.type === e.type && m.msg.detail === e.detail && m.logTime === ns(e.tick), `${what}: event ${i} (${e.type})`);
    if (e.impact) close(m.msg.impact.speed, e.impact.speed, `${what}: event ${i} impact speed`);
  });
  const scene = byTopic["/scene"][0].msg.entities;
  const cube = scene.find((e) => e.id === "obstacle/1");
  check(cube && cube.cubes.length === 1 && cube.cubes[0].size.x === 2, `${what}: the scene has the 2 m cube`);

  const attachments = [];
  for await (const a of reader.readAttachments()) attachments.push(a);
  check(attachments.length === 1 && attachments[0].name === "scenario.json", `${what}: the scenario attachment`);
  const scenario = JSON.parse(new TextDecoder().decode(attachments[0].data));
  check(scenario.name === recorded.header.scenario.name && scenario.seed === recorded.header.scenario.seed, `${what}: attachment is the scenario`);
  const metadata = [];
  for await (const m of reader.readMetadata()) metadata.push(m);
  check(metadata.length === 1 && metadata[0].metadata.get("assist") === "off", `${what}: session metadata (assist off)`);
  return { bytes, reader };
}

const sizes = {};
for (const compression of ["zstd", "lz4", "none"]) {
  const file = path.join(workdir, `headon-${compression}.mcap`);
  run(["export", session, "--mcap", file, "--mcap-compression", compression]);
  const { bytes, reader } = await readAll(file, compression);
  sizes[compression] = bytes.length;
  // Deterministic: the same session gives the same bytes.
  const again = path.join(workdir, `again-${compression}.mcap`);
  run(["export", session, "--mcap", again, "--mcap-compression", compression]);
  check(Buffer.compare(fs.readFileSync(again), Buffer.from(bytes)) === 0, `${compression}: re-export is byte-identical`);

  // Truncated in the middle of the data section: a streaming reader gets every message of the chunks that
  // end before the cut, then stops without an error.
  const cut = Math.floor(bytes.length * 0.6);
  const complete = reader.chunkIndexes.filter((ci) => ci.chunkStartOffset + ci.chunkLength <= BigInt(cut));
  let expected = 0;
  for (const ci of complete) {
    for (const [, offset] of ci.messageIndexOffsets) {
      const view = new DataView(bytes.buffer, bytes.byteOffset + Number(offset));
      // Message Index: opcode, u64 length, u16 channel, u32 byte length of (u64, u64) pairs
      expected += view.getUint32(1 + 8 + 2, true) / 16;
    }
  }
  const stream = new McapStreamReader({ decompressHandlers });
  stream.append(bytes.subarray(0, cut));
  let got = 0;
  for (let r; (r = stream.nextRecord()); ) if (r.type === "Message") got++;
  check(complete.length > 0 && got === expected, `${compression}: truncated at ${cut} bytes: ${got} messages read, ${expected} in the ${complete.length} complete chunks`);
  check(!stream.done(), `${compression}: the truncated stream is not done`);
}
// replay --mcap: the re-flight with the sensed cloud; the points sensor at rate 0 captures every control tick.
{
  const file = path.join(workdir, "replay.mcap");
  const out = run(["replay", session, "--mcap", file]);
  check(out.includes("replay identical"), "replay --mcap still checks the replay");
  const bytes = new Uint8Array(fs.readFileSync(file));
  const reader = await McapIndexedReader.Initialize({ readable: readable(bytes), decompressHandlers });
  const cloud = [...reader.channelsById.values()].find((c) => c.topic === "/cloud");
  check(cloud && reader.schemasById.get(cloud.schemaId).name === "foxglove.PointCloud", "replay: a /cloud channel of foxglove.PointCloud");
  let clouds = 0, poses = 0, points = 0;
  for await (const m of reader.readMessages({ topics: ["/cloud", "/pose"] })) {
    const msg = JSON.parse(new TextDecoder().decode(m.data));
    if (m.channelId === cloud.id) {
      clouds++;
      if (!officialValidators["foxglove.PointCloud"](msg)) check(false, "replay: /cloud against foxglove.PointCloud");
      const n = Buffer.from(msg.data, "base64").length;
      check(n % 12 === 0 && msg.point_stride === 12 && msg.frame_id === "base_link", "replay: cloud layout");
      points += n / 12;
    } else {
      poses++;
    }
  }
  check(poses === frames.length && clouds === frames.length, `replay: ${clouds} clouds, ${poses} poses, ${frames.length} frames`);
  check(points > 0, "replay: the clouds hold points");
}
check(sizes.zstd < sizes.none && sizes.lz4 < sizes.none, `compression shrinks the file (${JSON.stringify(sizes)})`);
console.log(`session ${fs.statSync(session).size} bytes; MCAP ${JSON.stringify(sizes)}; ${frames.length} frames, ${events.length} events`);
if (failures) {
  console.error(`${failures} check(s) failed`);
  process.exit(1);
}
console.log("all checks passed");
