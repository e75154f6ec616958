// Many clients at once on a running `tether run --live` graph: readers that must keep the full
// frame rate, one that stops reading (its socket paused: the server must drop for it, not
// grow), and clients that vanish: right after subscribing, and in the middle of a frame of
// their own. Prints one JSON line for live_protocol_test.cpp.
// usage: node foxglove_clients_check.js ws://127.0.0.1:PORT/ READERS SECONDS TETHER_PID
"use strict";
const fs = require("fs");
const net = require("net");
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const WebSocket = require("ws");

const [url, readersArg, secondsArg, pid] = process.argv.slice(2);
const readers = Number(readersArg), seconds = Number(secondsArg);
const report = { errors: [], rss_mb: [] };
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

function rssMb() {
  const m = /VmRSS:\s+(\d+) kB/.exec(fs.readFileSync(`/proc/${pid}/status`, "utf8"));
  return m ? Number(m[1]) / 1024 : -1;
}

function client(onMessage) {
  const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  const c = new FoxgloveClient({ ws });
  const s = { ws, c, n: 0, channels: [], stats: null };
  c.on("advertise", (chs) => {
    s.channels = chs;
    for (const ch of chs)
      if (ch.topic === "/frames/image" || ch.topic === "/tether/stats") {
        const id = c.subscribe(ch.id);
        if (ch.topic === "/tether/stats") s.statsSub = id;
      }
    if (onMessage === "vanish") setTimeout(() => ws._socket && ws._socket.destroy(), 50);
  });
  c.on("message", (m) => {
    if (m.subscriptionId === s.statsSub) s.stats = JSON.parse(new TextDecoder().decode(m.data));
    else s.n++;
  });
  c.on("error", () => {});
  return s;
}

// A raw TCP client that upgrades, then sends half a masked text frame and disappears.
function halfFrame() {
  const u = new URL(url);
  const sock = net.connect(Number(u.port), u.hostname, () => {
    sock.write(`GET ${u.pathname}${u.search} HTTP/1.1\r\nHost: ${u.host}\r\nUpgrade: websocket\r\n` +
      "Connection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n" +
      "Sec-WebSocket-Version: 13\r\nSec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n");
    setTimeout(() => {
      // FIN text frame, masked, 126-byte length field saying 1000 bytes; 10 of them sent.
      sock.write(Buffer.from([0x81, 0xfe, 0x03, 0xe8, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14]));
      setTimeout(() => sock.destroy(), 100);
    }, 200);
  });
  sock.on("error", () => {});
}

async function main() {
  const rs = [];
  for (let i = 0; i < readers; i++) rs.push(client("read"));
  const stalled = client("read");
  for (let i = 0; i < 3; i++) client("vanish");
  for (let i = 0; i < 3; i++) halfFrame();
  await sleep(1500);
  stalled.ws._socket.pause();  // stops reading: TCP fills, then the server's queue for it
  const n0 = rs.map((r) => r.n);
  const stats0 = rs[0].stats;
  const t0 = Date.now();
  for (let t = 0; t < seconds; t++) {
    report.rss_mb.push(rssMb());
    await sleep(1000);
  }
  const dt = (Date.now() - t0) / 1000;
  report.reader_hz = rs.map((r, i) => (r.n - n0[i]) / dt);
  report.rss_mb.push(rssMb());
  const st = rs[0].stats;
  report.clients_seen = st ? st.live.clients.length : -1;
  // The source's rate over the whole window, from its message counts.
  const frames = (x) => x.nodes.find((n) => n.name === "frames");
  report.frames_rate_hz = st && stats0
    ? (frames(st).messages - frames(stats0).messages) / (st.wall_s - stats0.wall_s) : -1;
  const worst = st ? st.live.clients.reduce((a, c) => (c.dropped > a.dropped ? c : a)) : null;
  report.stalled = worst;
  report.total_dropped = st ? st.live.dropped : -1;
  report.readers_dropped = st ? st.live.clients.filter((c) => c !== worst).map((c) => c.dropped) : [];
  for (const r of rs) r.c.close();
  stalled.ws._socket.destroy();
}

main()
  .catch((e) => report.errors.push(String(e && e.stack ? e.stack : e)))
  .finally(() => {
    console.log(JSON.stringify(report));
    process.exit(0);
  });
