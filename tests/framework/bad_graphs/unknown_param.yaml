# expect: 5:26: error: node 'count' (plugin 't_counter'): unknown parameter 'cuont'; did you mean 'count'? (`tether inspect t_counter` lists its parameters)
nodes:
  count:
    plugin: t_counter
    params: {step_ms: 5, cuont: 3}
  rec: {plugin: t_recorder}
edges:
  - count.value -> rec.value
