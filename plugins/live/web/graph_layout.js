// The graph as `tether dot` draws it (rankdir=LR, record nodes: inputs | name (plugin) |
// outputs), laid out here without Graphviz: nodes in columns by their longest path from a
// source (delayed feedback edges left out, as dot's constraint=false does), ordered in each
// column by the mean position of their neighbours, edges as curves from port to port.
"use strict";

const SVG_NS = "http://www.w3.org/2000/svg";
const PORT_H = 18, CHAR_W = 6.6, COL_GAP = 90, ROW_GAP = 28, PAD = 16;

function svgEl(tag, attrs, parent) {
  const e = document.createElementNS(SVG_NS, tag);
  for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, v);
  if (parent) parent.appendChild(e);
  return e;
}

function layoutGraph(graph) {
  const nodes = new Map(graph.nodes.map((n) => [n.name, { ...n, rank: 0 }]));
  const split = (ep) => { const i = ep.indexOf("."); return [ep.slice(0, i), ep.slice(i + 1)]; };
  const edges = graph.edges.map((e) => {
    const [fn, fp] = split(e.from), [tn, tp] = split(e.to);
    return { ...e, fn, fp, tn, tp };
  });
  // Columns: longest path over the forward edges, in topological order.
  const order = graph.topo_order.map((i) => graph.nodes[i].name);
  for (const name of order)
    for (const e of edges)
      if (!e.delayed && e.fn === name) nodes.get(e.tn).rank = Math.max(nodes.get(e.tn).rank, nodes.get(name).rank + 1);
  const ranks = [];
  for (const name of order) {
    const n = nodes.get(name);
    (ranks[n.rank] = ranks[n.rank] || []).push(n);
  }
  // Sizes: the three fields of the record.
  for (const n of nodes.values()) {
    const w = (list) => list.length ? Math.max(...list.map((p) => p.name.length)) * CHAR_W + 12 : 0;
    n.inW = w(n.inputs);
    n.outW = w(n.outputs);
    n.midW = Math.max(n.name.length, n.plugin.length + 2, 24) * CHAR_W + 14;
    n.w = n.inW + n.midW + n.outW;
    n.h = Math.max(n.inputs.length, n.outputs.length, 4) * PORT_H;
  }
  // Order in each column: a few sweeps of the neighbours' mean position.
  const pos = new Map();
  const setPos = () => ranks.forEach((r) => r.forEach((n, i) => pos.set(n.name, i)));
  setPos();
  for (let sweep = 0; sweep < 6; sweep++) {
    const forward = sweep % 2 === 0;
    const list = forward ? ranks.slice(1) : ranks.slice(0, -1).reverse();
    for (const r of list) {
      for (const n of r) {
        const nb = edges.filter((e) => !e.delayed && (forward ? e.tn === n.name : e.fn === n.name))
          .map((e) => pos.get(forward ? e.fn : e.tn));
        n.bary = nb.length ? nb.reduce((a, b) => a + b, 0) / nb.length : pos.get(n.name);
      }
      r.sort((a, b) => a.bary - b.bary);
      r.forEach((n, i) => pos.set(n.name, i));
    }
  }
  // Coordinates: columns left to right, each column centred vertically.
  const colH = ranks.map((r) => r.reduce((a, n) => a + n.h, 0) + ROW_GAP * (r.length - 1));
  const H = Math.max(...colH) + 2 * PAD + 30;
  let x = PAD;
  ranks.forEach((r, i) => {
    const colW = Math.max(...r.map((n) => n.w));
    let y = (H - colH[i]) / 2;
    for (const n of r) {
      n.x = x + (colW - n.w) / 2;
      n.y = y;
      y += n.h + ROW_GAP;
    }
    x += colW + COL_GAP;
  });
  return { nodes, edges, W: x - COL_GAP + PAD, H };
}

// Draws the layout into `container`; returns handles to update the live figures.
function drawGraph(container, graph) {
  const L = layoutGraph(graph);
  container.innerHTML = "";
  const svg = svgEl("svg", { width: L.W, height: L.H, viewBox: `0 0 ${L.W} ${L.H}` }, container);
  svgEl("defs", {}, svg).innerHTML =
    '<marker id="arrow" viewBox="0 0 10 10" refX="10" refY="5" markerWidth="7" markerHeight="7" orient="auto">' +
    '<path d="M0,0 L10,5 L0,10 z" fill="#555"/></marker>';
  const handles = { nodes: new Map(), edges: new Map() };
  const portY = (n, list, name) => n.y + (list.findIndex((p) => p.name === name) + 0.5) * (n.h / Math.max(list.length, 1));
  const edgeLayer = svgEl("g", {}, svg);
  for (const n of L.nodes.values()) {
    const g = svgEl("g", { class: "node", "data-node": n.name }, svg);
    svgEl("rect", { class: "box", x: n.x, y: n.y, width: n.w, height: n.h, rx: 2 }, g);
    if (n.inW) svgEl("line", { class: "sep", x1: n.x + n.inW, y1: n.y, x2: n.x + n.inW, y2: n.y + n.h }, g);
    if (n.outW) svgEl("line", { class: "sep", x1: n.x + n.w - n.outW, y1: n.y, x2: n.x + n.w - n.outW, y2: n.y + n.h }, g);
    n.inputs.forEach((p, i) => {
      const y = n.y + (i + 0.5) * (n.h / n.inputs.length);
      svgEl("text", { x: n.x + 5, y: y + 4 }, g).textContent = p.name;
      if (i) svgEl("line", { class: "sep", x1: n.x, y1: y - n.h / n.inputs.length / 2, x2: n.x + n.inW, y2: y - n.h / n.inputs.length / 2 }, g);
    });
    n.outputs.forEach((p, i) => {
      const y = n.y + (i + 0.5) * (n.h / n.outputs.length);
      svgEl("text", { x: n.x + n.w - n.outW + 5, y: y + 4 }, g).textContent = p.name;
      if (i) svgEl("line", { class: "sep", x1: n.x + n.w - n.outW, y1: y - n.h / n.outputs.length / 2, x2: n.x + n.w, y2: y - n.h / n.outputs.length / 2 }, g);
    });
    const cx = n.x + n.inW + n.midW / 2, cy = n.y + n.h / 2;
    svgEl("text", { class: "name", x: cx, y: cy - 16, "text-anchor": "middle" }, g).textContent = n.name;
    svgEl("text", { class: "plugin", x: cx, y: cy - 3, "text-anchor": "middle" }, g).textContent = `(${n.plugin})`;
    const rate = svgEl("text", { class: "nstat", x: cx, y: cy + 11, "text-anchor": "middle" }, g);
    const times = svgEl("text", { class: "nstat", x: cx, y: cy + 24, "text-anchor": "middle" }, g);
    handles.nodes.set(n.name, { rate, times });
  }
  for (const e of L.edges) {
    const a = L.nodes.get(e.fn), b = L.nodes.get(e.tn);
    const x1 = a.x + a.w, y1 = portY(a, a.outputs, e.fp), x2 = b.x, y2 = portY(b, b.inputs, e.tp);
    let d;
    if (x2 > x1) {
      const k = Math.max((x2 - x1) / 2, 30);
      d = `M${x1},${y1} C${x1 + k},${y1} ${x2 - k},${y2} ${x2},${y2}`;
    } else {  // a feedback edge runs back below the nodes
      const low = Math.max(a.y + a.h, b.y + b.h) + 22;
      d = `M${x1},${y1} C${x1 + 60},${low} ${x2 - 60},${low} ${x2},${y2}`;
    }
    const path = svgEl("path", { class: "edge" + (e.delayed ? " delayed" : ""), d, "marker-end": "url(#arrow)" }, edgeLayer);
    const mx = (x1 + x2) / 2, my = x2 > x1 ? (y1 + y2) / 2 - 4 : Math.max(a.y + a.h, b.y + b.h) + 14;
    const label = svgEl("text", { class: "elabel", x: mx, y: my, "text-anchor": "middle" }, edgeLayer);
    label.textContent = e.type + (e.policy !== "block" ? ` ${e.policy}` : "");
    handles.edges.set(`${e.from} -> ${e.to}`, { path, label, type: e.type, policy: e.policy, depth: e.depth, delayed: e.delayed });
  }
  return handles;
}
