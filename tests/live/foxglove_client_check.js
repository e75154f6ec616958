// Drives a running `tether run --live` graph with @foxglove/ws-protocol's FoxgloveClient (the
// client Foxglove itself is built on) over the `ws` package, and prints what it saw as one
// JSON line for live_protocol_test.cpp to check: channels, messages decoded with their
// advertised schemas, parameters read, set and refused, unsubscribe, reconnect.
// usage: node foxglove_client_check.js ws://127.0.0.1:PORT/[?token=...]
"use strict";
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const WebSocket = require("ws");

const url = process.argv[2];
const report = { errors: [] };
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

async function waitFor(what, pred, ms = 10000) {
  const end = Date.now() + ms;
  while (Date.now() < end) {
    const v = pred();
    if (v) return v;
    await sleep(20);
  }
  throw new Error("timed out waiting for " + what);
}

// A small JSON Schema check: types, required fields and nested properties, which is what the
// advertised schemas (Foxglove's and tether's) use.
function validate(value, schema, path, errors) {
  const types = schema.type === undefined ? [] : [].concat(schema.type);
  const typeOf = (v) =>
    Array.isArray(v) ? "array" : v === null ? "null" : Number.isInteger(v) ? "integer" : typeof v;
  if (types.length) {
    const t = typeOf(value);
    const ok = types.some((s) => s === t || (s === "number" && t === "integer") ||
      (s === "number" && typeof value === "string" && /^(NaN|-?Infinity)$/.test(value)));
    if (!ok) errors.push(`${path}: expected ${types.join("|")}, got ${t}`);
  }
  if (schema.required && value && typeof value === "object")
    for (const k of schema.required) if (!(k in value)) errors.push(`${path}: no field ${k}`);
  if (schema.properties && value && typeof value === "object" && !Array.isArray(value))
    for (const [k, sub] of Object.entries(schema.properties))
      if (k in value) validate(value[k], sub, `${path}.${k}`, errors);
  if (schema.items && Array.isArray(value))
    value.slice(0, 5).forEach((v, i) => validate(v, schema.items, `${path}[${i}]`, errors));
  if (schema.enum && !schema.enum.includes(value)) errors.push(`${path}: ${value} not in enum`);
}

function connect() {
  const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  const client = new FoxgloveClient({ ws });
  const s = { client, ws, channels: new Map(), messages: [], status: [], params: [], times: 0 };
  client.on("serverInfo", (i) => (s.serverInfo = i));
  client.on("advertise", (chs) => chs.forEach((c) => s.channels.set(c.id, c)));
  client.on("message", (m) => s.messages.push(m));
  client.on("status", (m) => s.status.push(m));
  client.on("parameterValues", (m) => s.params.push(m));
  client.on("time", () => s.times++);
  client.on("error", (e) => (s.error = String(e)));
  client.on("close", () => (s.closed = true));
  return s;
}

const byTopic = (s, topic) => [...s.channels.values()].find((c) => c.topic === topic);

async function main() {
  let s = connect();
  await waitFor("serverInfo and advertise", () => s.serverInfo && s.channels.size > 0);
  report.serverInfo = {
    name: s.serverInfo.name,
    capabilities: s.serverInfo.capabilities,
    sessionId: s.serverInfo.sessionId,
  };
  report.subprotocol = s.ws.protocol;
  report.channels = [...s.channels.values()].map((c) => ({
    topic: c.topic, encoding: c.encoding, schemaName: c.schemaName,
    schemaEncoding: c.schemaEncoding,
  }));

  // Subscribe: images, tracks, windows, commands and the run's statistics.
  const topics = ["/frames/image", "/kf/target", "/kf/window", "/head/command", "/tether/stats"];
  const subs = new Map();  // subscription id -> channel
  for (const t of topics) {
    const ch = byTopic(s, t);
    if (!ch) { report.errors.push("no channel " + t); continue; }
    subs.set(s.client.subscribe(ch.id), ch);
  }
  await waitFor("3 messages on every subscription", () =>
    [...subs.keys()].every((id) => s.messages.filter((m) => m.subscriptionId === id).length >= 3),
    15000);
  report.received = {};
  report.schemaErrors = [];
  report.stampsMatch = true;
  for (const [id, ch] of subs) {
    const mine = s.messages.filter((m) => m.subscriptionId === id);
    report.received[ch.topic] = mine.length;
    const schema = JSON.parse(ch.schema);
    for (const m of mine.slice(0, 5)) {
      const text = new TextDecoder().decode(m.data);
      const msg = JSON.parse(text);
      validate(msg, schema, ch.topic, report.schemaErrors);
      // The binary header's stamp is the message's own timestamp.
      if (msg.timestamp) {
        const ns = BigInt(msg.timestamp.sec) * 1000000000n + BigInt(msg.timestamp.nsec);
        if (ns !== m.timestamp) report.stampsMatch = false;
      }
      if (ch.topic === "/frames/image" && !report.image) {
        const bytes = Buffer.from(msg.data, "base64");
        report.image = { format: msg.format, bytes: bytes.length,
          jpeg: bytes[0] === 0xff && bytes[1] === 0xd8 };
      }
      if (ch.topic === "/kf/target" && !report.target) report.target = msg;
      if (ch.topic === "/tether/stats") report.stats = {
        nodes: msg.nodes.map((n) => n.name), edges: msg.edges.length,
        frames_rate_hz: (msg.nodes.find((n) => n.name === "frames") || {}).rate_hz,
        det_mean_us: (msg.nodes.find((n) => n.name === "det") || {}).mean_us,
        live: msg.live,
      };
    }
    const stamps = mine.map((m) => m.timestamp);
    report[`increasing:${ch.topic}`] = stamps.every((t, i) => i === 0 || t >= stamps[i - 1]);
  }

  // Parameters: all of them, then one.
  s.client.getParameters([], "all");
  const all = await waitFor("parameterValues all", () => s.params.find((p) => p.id === "all"));
  report.paramCount = all.parameters.length;
  const ws0 = all.parameters.find((p) => p.name === "kf.window_scale");
  report.windowScaleBefore = ws0 && ws0.value;
  report.windowScaleType = ws0 && ws0.type;
  report.kfQ = (all.parameters.find((p) => p.name === "kf.q") || {}).value;
  report.framesWidth = (all.parameters.find((p) => p.name === "frames.width") || {}).value;

  // A dynamic change, heard by a parameter subscription, then read back.
  s.client.subscribeParameterUpdates(["kf.window_scale"]);
  await sleep(100);
  s.client.setParameters([{ name: "kf.window_scale", value: 3.5 }], "set1");
  const set1 = await waitFor("setParameters reply", () => s.params.find((p) => p.id === "set1"));
  report.setReply = set1.parameters;
  const upd = await waitFor("parameter update", () =>
    s.params.find((p) => !p.id && p.parameters.some((q) => q.name === "kf.window_scale")));
  report.updateValue = upd.parameters.find((q) => q.name === "kf.window_scale").value;
  s.client.getParameters(["kf.window_scale"], "readback");
  const back = await waitFor("readback", () => s.params.find((p) => p.id === "readback"));
  report.readback = back.parameters.map((p) => p.value);

  // Refusals: out of range, static, unknown node, a name without a dot, a list for a number.
  const refusals = [
    ["range", "kf.window_scale", 50],
    ["static", "frames.width", 100],
    ["unknownNode", "nosuch.gain", 1],
    ["unknownParam", "kf.windowscale", 1],
    ["badName", "window_scale", 1],
    ["wrongType", "kf.max_misses", "many"],
  ];
  report.refusals = {};
  for (const [key, name, value] of refusals) {
    const before = s.status.length;
    s.client.setParameters([{ name, value }], "r-" + key);
    const reply = await waitFor("reply " + key, () => s.params.find((p) => p.id === "r-" + key));
    const st = await waitFor("status " + key, () => s.status.slice(before).find((x) => x.level === 2));
    report.refusals[key] = { message: st.message, reply: reply.parameters };
  }
  s.client.getParameters(["kf.window_scale"], "after-refusal");
  const after = await waitFor("after refusal", () => s.params.find((p) => p.id === "after-refusal"));
  report.windowScaleAfterRefusal = after.parameters[0].value;

  // Bad input never breaks the connection.
  s.ws.send("not json");
  s.ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: "x" }] }));
  s.ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 99, channelId: 123456 }] }));
  s.ws.send(JSON.stringify({ op: "frobnicate" }));
  await sleep(300);
  report.badInputStatuses = s.status.filter((x) => x.level >= 1).length;

  // Unsubscribe: the messages on that subscription stop.
  const imageSub = [...subs].find(([, ch]) => ch.topic === "/frames/image")[0];
  s.client.unsubscribe(imageSub);
  await sleep(400);  // frames in flight may still land
  const n0 = s.messages.filter((m) => m.subscriptionId === imageSub).length;
  await sleep(800);
  report.afterUnsubscribe = s.messages.filter((m) => m.subscriptionId === imageSub).length - n0;
  report.timeMessages = s.times;
  report.firstError = s.error || null;
  s.client.close();
  await waitFor("close", () => s.closed);

  // Reconnect: same server (sessionId), channels again, messages again.
  s = connect();
  await waitFor("serverInfo again", () => s.serverInfo && s.channels.size > 0);
  report.sameSession = s.serverInfo.sessionId === report.serverInfo.sessionId;
  const img = byTopic(s, "/frames/image");
  const id2 = s.client.subscribe(img.id);
  await waitFor("image after reconnect", () => s.messages.some((m) => m.subscriptionId === id2));
  report.receivedAfterReconnect = true;
  s.client.close();
}

main()
  .catch((e) => report.errors.push(String(e && e.stack ? e.stack : e)))
  .finally(() => {
    console.log(JSON.stringify(report, (k, v) => (typeof v === "bigint" ? v.toString() : v)));
    process.exit(0);
  });
