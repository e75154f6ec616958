# expect: 3:5: error: cannot open included graph file
include:
  - no_such_file.yaml
nodes:
  count: {plugin: t_counter}
  rec: {plugin: t_recorder}
edges:
  - count.value -> rec.value
