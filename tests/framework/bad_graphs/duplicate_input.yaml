# expect: 9:5: error: edge 'b.value -> rec.value': input 'rec.value' is already fed by the edge at
nodes:
  a: {plugin: t_counter}
  b: {plugin: t_counter}
  rec: {plugin: t_recorder}
edges:
  - a.value -> rec.value
  # a second edge into the same input
  - b.value -> rec.value
