nodes:
  a: {plugin: tick_sourc, params: {rate_hz: fast, count: [1, 2]}}
  a: {plugin: null_sink}
  "bad name": {plugin: null_sink}
  c: {plugin: pass_through, plugin: null_sink, extra: 1}
  d: {plugin: null_sink, thread: "not a name"}
nodes: {}
edges:
  - a.tick -> c.in
  - nowhere
  - {from: a.tick, to: c.in, policy: sometimes, depth: 0}
  - [a, b]
defaults: [1]
wrong: 1
