# expect: 6:5: error: edge 'cuont.value -> rec.value': no node named 'cuont'; did you mean 'count'?
nodes:
  count: {plugin: t_counter}
  rec: {plugin: t_recorder}
edges:
  - cuont.value -> rec.value
