// Writes a chunked MCAP log with the reference writer @mcap/core, its chunks compressed by the
// npm codecs @mcap/core's users plug in (lz4js for "lz4", @foxglove/wasm-zstd for "zstd"), reads
// it back with @mcap/core's own reader as a check, and writes what was written as JSON lines for
// our reader to compare with: every message's topic, sequence, times and payload (base64).
// Usage: node mcap_core_write_compressed.js FILE EXPECTED_JSONL none|lz4|zstd
//        (NODE_PATH must reach @mcap/core, lz4js and @foxglove/wasm-zstd)
"use strict";
const fs = require("fs");
const { McapWriter, McapStreamReader, TempBuffer } = require("@mcap/core");

async function codec(name) {
  if (name === "lz4") {
    const lz4 = require("lz4js");
    return {
      compress: (d) => lz4.compress(d),
      decompress: (d, size) => {
        const out = lz4.decompress(d, Number(size));
        if (out.length !== Number(size)) throw new Error(`lz4: ${out.length} bytes, expected ${size}`);
        return out;
      },
    };
  }
  if (name === "zstd") {
    const zstd = require("@foxglove/wasm-zstd");
    await zstd.isLoaded;
    return { compress: (d) => zstd.compress(d, 3), decompress: (d, size) => zstd.decompress(d, Number(size)) };
  }
  return null;
}

// Deterministic pseudo-random numbers, so every run writes the same log.
function rng(seed) {
  let s = seed >>> 0;
  return () => ((s = (s * 1664525 + 1013904223) >>> 0) / 2 ** 32);
}

async function main() {
  const [file, expectedFile, compression] = process.argv.slice(2);
  const c = await codec(compression);
  const buffer = new TempBuffer();
  const writer = new McapWriter({
    writable: buffer,
    chunkSize: 4096,
    compressChunk: c ? (data) => ({ compression, compressedData: c.compress(data) }) : undefined,
  });
  await writer.start({ profile: "", library: `@mcap/core ${compression}` });
  const enc = new TextEncoder();
  const target = await writer.registerSchema({ name: "tether.Target", encoding: "jsonschema", data: enc.encode("{}") });
  const blob = await writer.registerSchema({ name: "acme.Blob", encoding: "jsonschema", data: enc.encode('{"type":"object"}') });
  const channels = [
    { topic: "/measurement", id: await writer.registerChannel({ topic: "/measurement", schemaId: target, messageEncoding: "json", metadata: new Map() }) },
    { topic: "/blob", id: await writer.registerChannel({ topic: "/blob", schemaId: blob, messageEncoding: "json", metadata: new Map([["k", "v"]]) }) },
    { topic: "/raw", id: await writer.registerChannel({ topic: "/raw", schemaId: 0, messageEncoding: "json", metadata: new Map() }) },
  ];
  const random = rng(7);
  const expected = [];
  for (let i = 0; i < 400; i++) {
    const ch = channels[i % 3];
    const t = 1_000_000_000n + BigInt(i) * 25_000_000n;
    let msg;
    if (ch.topic === "/measurement") {
      msg = { present: i % 11 !== 4, center: { x: 100 + random() * 50, y: 80 - random() * 30 }, id: 1 + (i % 2) };
    } else if (ch.topic === "/blob") {
      // Very compressible (long runs) and incompressible parts, some of them large.
      const run = "A".repeat(i % 50 === 1 ? 200000 : 10 + (i % 97));
      let noise = "";
      for (let k = 0; k < (i % 7) * 40; k++) noise += String.fromCharCode(33 + Math.floor(random() * 90));
      msg = { run, noise: noise.replace(/["\\]/g, "x") };
    } else {
      msg = i % 13 === 0 ? {} : { v: i, w: random() };
    }
    const data = enc.encode(JSON.stringify(msg));
    await writer.addMessage({ channelId: ch.id, sequence: i, logTime: t, publishTime: t + 1n, data });
    expected.push(JSON.stringify({ topic: ch.topic, sequence: i, log_time: t.toString(), publish_time: (t + 1n).toString(), data: Buffer.from(data).toString("base64") }));
  }
  await writer.end();
  const bytes = buffer.get();
  fs.writeFileSync(file, bytes);
  fs.writeFileSync(expectedFile, expected.join("\n") + "\n");

  // @mcap/core reads back what it wrote, CRCs checked, chunks decompressed by the same codec.
  const reader = new McapStreamReader({
    validateCrcs: true,
    decompressHandlers: c ? { [compression]: (d, size) => c.decompress(d, size) } : {},
  });
  reader.append(bytes);
  let messages = 0, chunks = 0;
  const compressions = {};
  for (let rec; (rec = reader.nextRecord()); ) if (rec.type === "Message") messages++;
  if (!reader.done() || messages !== 400) throw new Error(`@mcap/core read back ${messages} messages`);
  // Count the chunks and their compression from the file itself (the stream reader hides them).
  for (let pos = 8; pos + 9 <= bytes.length; ) {
    const op = bytes[pos];
    const len = Number(Buffer.from(bytes.subarray(pos + 1, pos + 9)).readBigUInt64LE());
    if (op === 0x06) {
      chunks++;
      const at = pos + 9 + 8 + 8 + 8 + 4;
      const n = Buffer.from(bytes.subarray(at, at + 4)).readUInt32LE();
      const name = Buffer.from(bytes.subarray(at + 4, at + 4 + n)).toString("latin1") || "none";
      compressions[name] = (compressions[name] || 0) + 1;
    }
    if (op === 0x02) break;
    pos += 9 + len;
  }
  console.log(JSON.stringify({ bytes: bytes.length, chunks, messages, compression, compressions }));
}

main().catch((e) => {
  console.error(e);
  process.exit(1);
});
