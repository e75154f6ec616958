// Reads a ROS 2 bag's .mcap with libraries no one here wrote, and prints one JSON line: the
// file's profile and rosbag2 Metadata record, each topic's type and count, and every message
// decoded by @foxglove/rosmsg2-serialization. Types in @foxglove/rosmsg-msgs-common (the
// official ROS 2 Jazzy definitions) decode with those, and the file's ros2msg text must list
// the same fields; others (vision_msgs, tether_msgs) decode with the file's text as parsed by
// @foxglove/rosmsg. Each topic's first message is given (typed arrays as their length).
// Usage: node ros2_bag_check.js FILE.mcap   (NODE_PATH must reach the packages)
"use strict";
const fs = require("fs");
const { McapIndexedReader } = require("@mcap/core");
const { MessageReader } = require("@foxglove/rosmsg2-serialization");
const { parse } = require("@foxglove/rosmsg");
const official = require("@foxglove/rosmsg-msgs-common").ros2jazzy;

const short = (t) => t.replace("/msg/", "/");

// The root definition and every one it depends on, from the official set.
function closure(type) {
  const out = [];
  const seen = new Set();
  const visit = (t) => {
    if (seen.has(t)) return;
    seen.add(t);
    const d = official[t];
    if (!d) throw new Error(`no official definition of ${t}`);
    out.push(d);
    for (const f of d.definitions) if (f.isComplex && !f.isConstant) visit(short(f.type));
  };
  visit(type);
  return out;
}

const fieldsOf = (d) =>
  d.definitions.filter((f) => !f.isConstant).map((f) => `${f.type.split("/").pop()}${f.isArray ? "[]" : ""} ${f.name}`);

function plain(v) {
  if (typeof v === "bigint") return v.toString();
  if (ArrayBuffer.isView(v)) return { bytes: v.length };
  if (Array.isArray(v)) return v.map(plain);
  if (v && typeof v === "object") return Object.fromEntries(Object.entries(v).map(([k, x]) => [k, plain(x)]));
  return v;
}

async function main() {
  const bytes = fs.readFileSync(process.argv[2]);
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
  };
  const lz4 = require("lz4js");
  const zstd = require("@foxglove/wasm-zstd");
  await zstd.isLoaded;
  const decompressHandlers = {
    lz4: (d, size) => lz4.decompress(d, Number(size)),
    zstd: (d, size) => zstd.decompress(d, Number(size)),
  };
  const r = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  const out = { profile: r.header.profile, library: r.header.library, topics: {}, errors: [], total: 0 };
  out.metadata = {};
  for await (const m of r.readMetadata()) out.metadata[m.name] = Object.fromEntries(m.metadata);
  const readers = new Map();
  for (const [id, ch] of r.channelsById) {
    const schema = r.schemasById.get(ch.schemaId);
    const t = { type: schema.name, schema_encoding: schema.encoding, message_encoding: ch.messageEncoding,
                count: 0, decoded: 0, qos: ch.metadata.get("offered_qos_profiles") };
    out.topics[ch.topic] = t;
    const text = new TextDecoder().decode(schema.data);
    const fromFile = parse(text, { ros2: true });
    let defs = fromFile;
    t.source = "file";
    if (official[short(schema.name)]) {
      defs = closure(short(schema.name));
      t.source = "official";
      const a = fieldsOf(defs[0]).join(", "), b = fieldsOf(fromFile[0]).join(", ");
      if (a !== b) out.errors.push(`${ch.topic}: the file's ${schema.name} has fields [${b}], the official one [${a}]`);
    }
    readers.set(id, new MessageReader(defs));
  }
  for await (const m of r.readMessages()) {
    const ch = r.channelsById.get(m.channelId);
    const t = out.topics[ch.topic];
    t.count++;
    out.total++;
    try {
      const msg = readers.get(m.channelId).readMessage(m.data);
      t.decoded++;
      if (t.decoded === 1) {
        t.first = plain(msg);
        t.first_log_time = m.logTime.toString();
      }
      t.last = plain(msg);
    } catch (e) {
      out.errors.push(`${ch.topic} message at ${m.logTime}: ${e.message}`);
    }
  }
  console.log(JSON.stringify(out));
}

main().catch((e) => {
  console.log(JSON.stringify({ errors: [`fatal: ${e.stack}`] }));
  process.exit(1);
});
