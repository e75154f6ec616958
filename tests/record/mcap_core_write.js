// Writes a chunked MCAP log with the reference writer @mcap/core, for our reader to read:
// 50 tether.Target messages in chunks of about 1 kB, with message and chunk indexes.
// Usage: node mcap_core_write.js FILE SCHEMA_FILE   (NODE_PATH must reach @mcap/core)
"use strict";
const fs = require("fs");
const { McapWriter, TempBuffer } = require("@mcap/core");

async function main() {
  const [file, schemaFile] = process.argv.slice(2);
  const buffer = new TempBuffer();
  const writer = new McapWriter({ writable: buffer, chunkSize: 1024 });
  await writer.start({ profile: "", library: "@mcap/core test" });
  const schemaId = await writer.registerSchema({
    name: "tether.Target",
    encoding: "jsonschema",
    data: fs.readFileSync(schemaFile),
  });
  const channelId = await writer.registerChannel({
    topic: "/measurement", schemaId, messageEncoding: "json", metadata: new Map(),
  });
  for (let i = 0; i < 50; i++) {
    const t = 1_000_000_000n + BigInt(i) * 40_000_000n;
    const msg = {
      timestamp: { sec: Number(t / 1_000_000_000n), nsec: Number(t % 1_000_000_000n) },
      present: i % 7 !== 3, center: { x: 100 + i * 0.5, y: 80 - i / 3 }, area: 400,
      box: { x: 90 + i * 0.5, y: 70, width: 20, height: 60 }, confidence: 0.9, depth_m: 0, id: 1,
    };
    await writer.addMessage({
      channelId, sequence: i, logTime: t, publishTime: t,
      data: new TextEncoder().encode(JSON.stringify(msg)),
    });
  }
  await writer.end();
  fs.writeFileSync(file, buffer.get());
}

main().catch((e) => {
  console.error(e);
  process.exit(1);
});
