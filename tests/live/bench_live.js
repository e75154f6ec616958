// The live view's cost to the graph (docs/live.md, "Cost"): the demo graph run without --live,
// and with --live and 0, 1 and 8 clients that subscribe to every channel and read everything, configurations
// interleaved (none, 0, 1, 8, none, 0, ...) so that a change in the machine's load hits them alike;
// and the server's memory while a client subscribed to everything stops reading.
// usage: node bench_live.js TETHER GRAPH REPEATS paced|unpaced|stall OUTDIR
"use strict";
const fs = require("fs");
const { spawn } = require("child_process");
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const WebSocket = require("ws");

const [tether, graph, repeatsArg, mode, outdir] = process.argv.slice(2);
const repeats = Number(repeatsArg);
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

function sets() {
  const s = [`overlay.path=${outdir}/overlay.avi`, `targets.path=${outdir}/targets.csv`,
    `head_commands.path=${outdir}/pt.csv`, `base_commands.path=${outdir}/base.csv`];
  if (mode === "paced") s.push("frames.realtime=true", "frames.fps=15", "frames.frames=150");
  if (mode === "stall") s.push("frames.realtime=true", "frames.fps=15", "frames.frames=450",
    "frames.width=1280", "frames.height=960");
  return s.flatMap((x) => ["--set", x]);
}

// Starts tether (without the live view when `live` is false); resolves when it runs.
function start(live = true) {
  const p = spawn(tether, ["run", graph, ...(live ? ["--live", "0"] : []), "--stats", ...sets()],
    { stdio: ["ignore", "ignore", "pipe"] });
  if (!live) { p.done = new Promise((resolve) => p.on("exit", (code) => resolve({ code, err: p.err }))); }
  let err = "";
  p.err = "";
  p.stderr.on("data", (d) => { p.err += d; });
  if (!live) return Promise.resolve(p);
  const up = new Promise((resolve, reject) => {
    p.stderr.on("data", (d) => {
      err += d;
      const m = /live view: http:\/\/([0-9.]+:[0-9]+)\//.exec(err);
      if (m && !p.url) { p.url = "ws://" + m[1] + "/"; resolve(p); }
    });
    p.on("exit", () => reject(new Error("tether ended early:\n" + err)));
  });
  p.done = new Promise((resolve) => p.on("exit", (code) => resolve({ code, err })));
  return up;
}

function client(url, read = true) {
  const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  const c = new FoxgloveClient({ ws });
  const s = { ws, c, n: 0, bytes: 0, ready: false };
  c.on("advertise", (chs) => { for (const ch of chs) c.subscribe(ch.id); s.ready = true; });
  c.on("message", (m) => { s.n++; s.bytes += m.data.byteLength; });
  c.on("error", () => {});
  return s;
}

// The figures of a run from its --stats table.
function parse(err) {
  const node = (name) => {
    const m = new RegExp(`^${name}\\s+(\\d+)\\s+([\\d.]+)\\s+([\\d.]+)\\s+([\\d.]+)`, "m").exec(err);
    return m ? { messages: Number(m[1]), mean_us: Number(m[2]) } : null;
  };
  const lat = (name) => {
    const all = [...err.matchAll(new RegExp(`^${name}\\s+(\\d+)\\s+([\\d.]+)\\s+([\\d.]+)\\s+([\\d.]+)$`, "gm"))];
    const m = all[all.length - 1];  // the latency table comes after the node table
    return m ? { p50_us: Number(m[2]), p99_us: Number(m[3]) } : null;
  };
  const wall = Number((/wall time ([\d.]+) s/.exec(err) || [])[1]);
  const frames = node("frames");
  return { wall_s: wall, frames: frames && frames.messages, fps: frames && frames.messages / wall,
    det_mean_us: (node("det") || {}).mean_us, base_latency: lat("base_commands"),
    head_latency: lat("head_commands") };
}

function rssMb(pid) {
  try {
    const m = /VmRSS:\s+(\d+) kB/.exec(fs.readFileSync(`/proc/${pid}/status`, "utf8"));
    return m ? Number(m[1]) / 1024 : NaN;
  } catch (e) { return NaN; }
}

// nClients -1: no --live at all.
async function runOnce(nClients) {
  const p = await start(nClients >= 0);
  const cs = [];
  for (let i = 0; i < nClients; i++) cs.push(client(p.url));
  const { err } = await p.done;
  const r = parse(err);
  r.clients = nClients;
  r.received = cs.map((c) => c.n);
  r.received_mb = cs.map((c) => +(c.bytes / 1e6).toFixed(1));
  for (const c of cs) c.ws.terminate();
  return r;
}

async function stall(read) {
  const p = await start();
  const c = client(p.url);
  await sleep(1500);
  if (!read) c.ws._socket.pause();
  const rss = [];
  const t0 = Date.now();
  while (p.exitCode === null && Date.now() - t0 < 26000) {
    rss.push(+rssMb(p.pid).toFixed(1));
    await sleep(1000);
  }
  p.kill("SIGINT");
  const { err } = await p.done;
  c.ws.terminate();
  const dropped = Number((/(\d+) frames dropped for slow clients/.exec(err) || [])[1]);
  return { read, rss_mb: rss, dropped, ...parse(err) };
}

(async () => {
  const results = [];
  if (mode === "stall") {
    for (let i = 0; i < repeats; i++) for (const read of [true, false]) results.push(await stall(read));
  } else {
    for (let i = 0; i < repeats; i++)
      for (const n of [-1, 0, 1, 8]) {
        const r = await runOnce(n);
        r.repeat = i;
        results.push(r);
        console.error(JSON.stringify(r));
      }
  }
  console.log(JSON.stringify({ mode, results }));
  process.exit(0);
})().catch((e) => { console.log(JSON.stringify({ error: String(e) })); process.exit(1); });
