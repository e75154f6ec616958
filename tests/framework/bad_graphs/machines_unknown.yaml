# A node names a machine the graph does not list.
# expect: 6:38: error: node 'rec': unknown machine 'robto'; did you mean 'robot'? (the graph's machines, at
machines: [robot, laptop]
nodes:
  count: {plugin: t_counter, machine: robot}
  rec: {plugin: t_recorder, machine: robto}
  other: {plugin: t_counter, machine: laptop}
edges:
  - count.value -> rec.value
