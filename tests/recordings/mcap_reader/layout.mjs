// The Lichtblick layout shipped in docs/lichtblick/ against what the export writes: the mosaic names every panel
// once and only panels that are configured, the panel types are ones Lichtblick has, and every topic a panel
// shows and every series a Plot panel draws exists in a real `replay --mcap` file (the first message of the
// topic has a number at the path). Usage: node layout.mjs PAVTRAINER LAYOUT WORKDIR.
import { execFileSync } from "node:child_process";
import fs from "node:fs";
import path from "node:path";
import { createRequire } from "node:module";
import { McapIndexedReader } from "@mcap/core";
import { decompress as zstdDecompress } from "fzstd";

const require = createRequire(import.meta.url);
const lz4 = require("lz4js");
const [pavtrainer, layoutPath, workdir] = process.argv.slice(2);
if (!pavtrainer || !layoutPath || !workdir) throw new Error("usage: node layout.mjs PAVTRAINER LAYOUT WORKDIR");
fs.rmSync(workdir, { recursive: true, force: true });
fs.mkdirSync(workdir, { recursive: true });

let failures = 0;
const check = (cond, what) => {
  if (!cond) {
    failures++;
    console.error(`FAIL: ${what}`);
  }
};

const layout = JSON.parse(fs.readFileSync(layoutPath, "utf8"));
const panels = layout.configById;
const leaves = (node) => (typeof node === "string" ? [node] : [...leaves(node.first), ...leaves(node.second)]);
const inMosaic = leaves(layout.layout);
check(new Set(inMosaic).size === inMosaic.length, `a panel appears twice in the mosaic: ${inMosaic}`);
check(JSON.stringify([...inMosaic].sort()) === JSON.stringify(Object.keys(panels).sort()),
      `mosaic ${inMosaic} != configured ${Object.keys(panels)}`);
for (const id of Object.keys(panels))
  check(["3D", "Plot", "RosOut"].includes(id.split("!")[0]), `panel ${id}: not a Lichtblick panel type used here`);
for (const key of ["globalVariables", "userNodes", "playbackConfig"]) check(key in layout, `layout has no ${key}`);

// A session with the sensed cloud: replay --mcap re-flies it and adds /cloud.
const session = path.join(workdir, "headon.json");
const mcap = path.join(workdir, "headon.mcap");
execFileSync(pavtrainer, ["fly", "--scenario", "paper-headon", "--duration", "4", "--record", session]);
execFileSync(pavtrainer, ["replay", session, "--mcap", mcap]);
const bytes = fs.readFileSync(mcap);
const reader = await McapIndexedReader.Initialize({
  readable: {
    size: async () => BigInt(bytes.length),
    read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
  },
  decompressHandlers: { zstd: (buf) => zstdDecompress(buf), lz4: (buf, size) => lz4.decompress(buf, Number(size)) },
});
const first = {};
for await (const m of reader.readMessages()) {
  const topic = reader.channelsById.get(m.channelId).topic;
  if (!(topic in first)) first[topic] = JSON.parse(new TextDecoder().decode(m.data));
}
const topics = new Set([...reader.channelsById.values()].map((c) => c.topic));

const shown = [];
for (const [id, cfg] of Object.entries(panels)) {
  if (id.startsWith("3D!")) shown.push(...Object.keys(cfg.topics ?? {}).filter((t) => t !== "/scene/moving"));
  if (id.startsWith("RosOut!")) shown.push(cfg.topicToRender);
  for (const p of cfg.paths ?? []) {
    const [topic, ...field] = p.value.split(".");
    shown.push(topic);
    let v = first[topic];
    for (const k of field) v = v?.[k];
    check(typeof v === "number", `${id}: ${p.value} is not a number in the first ${topic} message (${v})`);
    check(typeof p.label === "string" && p.label.length > 0, `${id}: ${p.value} has no label`);
  }
}
for (const t of shown) check(topics.has(t), `the layout shows ${t}; the export has no such channel (${[...topics]})`);
// /scene/moving exists only where the scenario moves something: the layout may list it (the head-on cube is still).
console.log(`${Object.keys(panels).length} panels, ${shown.length} topics and series checked against ${topics.size} channels`);
if (failures) {
  console.error(`${failures} failures`);
  process.exit(1);
}
