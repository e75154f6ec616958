// Reads an MCAP log with the reference reader @mcap/core and prints one JSON line of what it
// found: every record by type, messages per topic, the summary's statistics, and any error.
// Message payloads are parsed as JSON and checked against the required fields of their
// channel's JSON schema; image data is base64-decoded and its JPEG/PNG signature or its raw
// size checked.
// Usage: node mcap_core_check.js FILE   (NODE_PATH must reach @mcap/core)
"use strict";
const fs = require("fs");
const { McapStreamReader, McapIndexedReader } = require("@mcap/core");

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
  const reader = new McapStreamReader({ validateCrcs: true });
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
      const indexed = await McapIndexedReader.Initialize({ readable });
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
