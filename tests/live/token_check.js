// The token: without it (or with a wrong one) the page and the WebSocket are refused; with it
// both work. Prints one JSON line for live_protocol_test.cpp.
// usage: node token_check.js http://127.0.0.1:PORT/ TOKEN
"use strict";
const http = require("http");
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const WebSocket = require("ws");

const [base, token] = process.argv.slice(2);
const report = { errors: [] };

const get = (url) => new Promise((resolve) => {
  // agent false: a fresh connection each time (the server closes it after each answer).
  http.get(url, { agent: false }, (res) => { res.resume(); resolve(res.statusCode); }).on("error", (e) => resolve(String(e)));
});

// Resolves to "open" with the server's name, or the HTTP status that refused the upgrade.
const ws = (url) => new Promise((resolve) => {
  const s = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  const c = new FoxgloveClient({ ws: s });
  c.on("serverInfo", (i) => { resolve("open " + i.name); c.close(); });
  s.on("unexpected-response", (req, res) => resolve(res.statusCode));
  c.on("error", () => {});
  setTimeout(() => resolve("timeout"), 5000);
});

(async () => {
  const wsBase = "ws" + base.slice(4);
  report.pageWithout = await get(base);
  report.pageWrong = await get(base + "?token=nope");
  report.pageWith = await get(base + "?token=" + encodeURIComponent(token));
  report.apiWithout = await get(base + "api/graph");
  report.wsWithout = await ws(wsBase);
  report.wsWrong = await ws(wsBase + "?token=nope");
  report.wsWith = await ws(wsBase + "?token=" + encodeURIComponent(token));
  // Without the Foxglove subprotocol the upgrade is refused too.
  report.wsNoProtocol = await new Promise((resolve) => {
    const s = new WebSocket(wsBase + "?token=" + encodeURIComponent(token));
    s.on("unexpected-response", (req, res) => resolve(res.statusCode));
    s.on("open", () => { resolve("open"); s.close(); });
    s.on("error", () => {});
  });
})()
  .catch((e) => report.errors.push(String(e)))
  .finally(() => { console.log(JSON.stringify(report)); process.exit(0); });
