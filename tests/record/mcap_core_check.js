// Reads an MCAP log with the reference reader @mcap/core and prints one JSON line of what it
// found: every record by type, messages per topic, the summary's statistics, and any error.
// Message payloads are parsed as JSON and checked against the required fields of their
// channel's JSON schema; image data is base64-decoded and its JPEG/PNG signature or its raw
// size checked.
// Compressed chunks are read with the codecs @mcap/core's users plug in (lz4js,
// @foxglove/wasm-zstd); the indexed reader then reads every message through the chunk indexes
// (and a time range through them, the seek a player does).
// Usage: node mcap_core_check.js FILE   (NODE_PATH must reach @mcap/core, lz4js, wasm-zstd)
"use strict";
const fs = require("fs");
const { McapStreamReader, McapIndexedReader } = require("@mcap/core");

async function decompressHandlers() {
  const lz4 = require("lz4js");
  const zstd = require("@foxglove/wasm-zstd");
  await zstd.isLoaded;
  return {
    lz4: (data, size) => lz4.decompress(data, Number(size)),
    zstd: (data, size) => zstd.decompress(data, Number(size)),
  };
}

function checkRequired(schema, value, path, errors) {
  if (!schema || typeof schema !== "object") return;
  if (schema.type === "object" && value !== null && typeof value === "object") {
    for (const key of schema.required || [])
      if (!(key in value)) errors.push(`${path}: missing required field '${key}'`);
    for (const [key, sub] of Object.entries(schema.properties || {}))
      if (key in value) checkRequired(sub, value[key], `${path}.${key}`, errors);
  }
}

async function main() {
  const file = process.argv[2];
  const bytes = fs.readFileSync(file);
  const out = { records: {}, messages: {}, total: 0, done: false, errors: [], images: 0, raw_images: 0 };
  const schemas = new Map();
  const channels = new Map();
  const handlers = await decompressHandlers();
  const reader = new McapStreamReader({ validateCrcs: true, decompressHandlers: handlers });
  reader.append(bytes);
  try {
    for (let rec; (rec = reader.nextRecord()); ) {
      out.records[rec.type] = (out.records[rec.type] || 0) + 1;
      if (rec.type === "Schema") schemas.set(rec.id, rec);
      if (rec.type === "Channel") channels.set(rec.id, rec);
      if (rec.type !== "Message") continue;
      const channel = channels.get(rec.channelId);
      out.messages[channel.topic] = (out.messages[channel.topic] || 0) + 1;
      out.total++;
      const schema = schemas.get(channel.schemaId);
      const msg = JSON.parse(Buffer.from(rec.data).toString("utf8"));
      if (schema && schema.encoding === "jsonschema") {
        const s = JSON.parse(Buffer.from(schema.data).toString("utf8"));
        checkRequired(s, msg, channel.topic, out.errors);
      }
      if (schema && schema.name === "foxglove.CompressedImage") {
        const data = Buffer.from(msg.data, "base64");
        const jpeg = data[0] === 0xff && data[1] === 0xd8;
        const png = data.slice(1, 4).toString("latin1") === "PNG";
        if (!(msg.format === "jpeg" ? jpeg : png))
          out.errors.push(`${channel.topic}: data is not a ${msg.format} image`);
        out.images++;
      }
      if (schema && schema.name === "foxglove.RawImage") {
        const data = Buffer.from(msg.data, "base64");
        if (data.length < msg.step * msg.height)
          out.errors.push(`${channel.topic}: raw image has ${data.length} bytes, needs ${msg.step * msg.height}`);
        out.raw_images++;
      }
    }
    out.done = reader.done();
  } catch (e) {
    out.errors.push(`stream reader: ${e.message}`);
  }

  if (out.done) {
    // The indexed reader checks the footer, the summary CRC and reads the statistics.
    const readable = {
      size: async () => BigInt(bytes.length),
      read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
    };
    try {
      const indexed = await McapIndexedReader.Initialize({ readable, decompressHandlers: handlers });
      const st = indexed.statistics;
      out.statistics = {
        messageCount: Number(st.messageCount),
        channelCount: st.channelCount,
        schemaCount: st.schemaCount,
        messageStartTime: st.messageStartTime.toString(),
        messageEndTime: st.messageEndTime.toString(),
        channelMessageCounts: Object.fromEntries(
          [...st.channelMessageCounts].map(([id, n]) => [indexed.channelsById.get(id).topic, Number(n)]),
        ),
      };
      out.library = indexed.header.library;
      // Every message again, through the chunk indexes and message indexes, in log-time order.
      out.chunk_indexes = indexed.chunkIndexes.length;
      out.chunk_compressions = {};
      for (const ci of indexed.chunkIndexes)
        out.chunk_compressions[ci.compression || "none"] = (out.chunk_compressions[ci.compression || "none"] || 0) + 1;
      let n = 0, last = -1n, ordered = true;
      for await (const m of indexed.readMessages()) {
        if (m.logTime < last) ordered = false;
        last = m.logTime;
        n++;
      }
      out.indexed_total = n;
      out.indexed_ordered = ordered;
      // A seek: the middle third of the time range, read through the index alone.
      const t0 = st.messageStartTime, t1 = st.messageEndTime;
      const from = t0 + (t1 - t0) / 3n, to = t0 + (2n * (t1 - t0)) / 3n;
      let inRange = 0, outside = 0;
      for await (const m of indexed.readMessages({ startTime: from, endTime: to })) {
        if (m.logTime < from || m.logTime > to) outside++;
        inRange++;
      }
      out.seek = { start: from.toString(), end: to.toString(), messages: inRange, outside };
      out.metadata = indexed.metadataIndexes.map((m) => m.name);
    } catch (e) {
      out.errors.push(`indexed reader: ${e.message}`);
    }
  }
  console.log(JSON.stringify(out));
}

main().catch((e) => {
  console.log(JSON.stringify({ errors: [`fatal: ${e.message}`] }));
  process.exit(1);
});
