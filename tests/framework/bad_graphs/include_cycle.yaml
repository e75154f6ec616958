# expect: include_cycle_b.yaml:2:10: error: include cycle
include: include_cycle_b.yaml
nodes:
  count: {plugin: t_counter}
  rec: {plugin: t_recorder}
edges:
  - count.value -> rec.value
