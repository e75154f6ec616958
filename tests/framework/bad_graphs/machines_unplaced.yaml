# Some nodes name a machine and one does not, and the file has no default_machine: the graph
# would not say where that node runs.
# expect: 6:3: error: node 'rec' has no machine, but the graph is split across machines (node 'count' runs on 'robot' at
nodes:
  count: {plugin: t_counter, machine: robot}
  rec: {plugin: t_recorder}
edges:
  - count.value -> rec.value
