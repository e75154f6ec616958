// foxglove_server's streams seen by @foxglove/ws-protocol's client: channels advertised as
// their first messages arrive, messages on subscription, no parameters. One JSON line out.
// usage: node fox_node_check.js ws://127.0.0.1:PORT/
"use strict";
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const WebSocket = require("ws");

const report = { errors: [], channels: {}, received: {} };
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

(async () => {
  const ws = new WebSocket(process.argv[2], [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  const c = new FoxgloveClient({ ws });
  const byId = new Map();
  c.on("serverInfo", (i) => (report.capabilities = i.capabilities));
  c.on("advertise", (chs) => {
    for (const ch of chs) {
      report.channels[ch.topic] = ch.schemaName;
      byId.set(c.subscribe(ch.id), ch);
    }
  });
  c.on("message", (m) => {
    const ch = byId.get(m.subscriptionId);
    report.received[ch.topic] = (report.received[ch.topic] || 0) + 1;
    if (ch.topic === "/camera" && !report.format)
      report.format = JSON.parse(new TextDecoder().decode(m.data)).format;
  });
  c.on("status", (s) => (report.status = s.message));
  c.on("error", () => {});
  const end = Date.now() + 10000;
  while (Date.now() < end && !((report.received["/camera"] || 0) >= 5 && (report.received["/truth"] || 0) >= 5))
    await sleep(50);
  c.getParameters([], "p");
  await sleep(300);
  c.close();
})()
  .catch((e) => report.errors.push(String(e)))
  .finally(() => { console.log(JSON.stringify(report)); process.exit(0); });
