# expect: 5:3: error: node 'sink': parameter 'device' is required (a required path); add it under params
# expect: 5:3: error: node 'sink': required input 'target' (Target) is not connected
nodes:
  count: {plugin: t_counter}
  sink: {plugin: t_target_sink}
  rec: {plugin: t_recorder}
edges:
  - count.value -> rec.value
