#set clock.count=50
#set relay.missing=1
include: [common.yaml]
defaults: {policy: keep-latest, depth: 2}
description: a graph split over two files
nodes:
  sink: {plugin: null_sink, thread: io}
edges:
  - clock.tick -> sink.in
#file common.yaml
nodes:
  clock: {plugin: tick_source, params: {rate_hz: 10, count: 5, path: "${graph_dir}/x"}}
