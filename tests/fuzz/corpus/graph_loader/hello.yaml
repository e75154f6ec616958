nodes:
  clock: {plugin: tick_source, params: {rate_hz: 100, count: 300}}
  relay: {plugin: pass_through}
  sink:  {plugin: null_sink}
edges:
  - clock.tick -> relay.in
  - {from: relay.out, to: sink.in, policy: drop-oldest, depth: 4}
