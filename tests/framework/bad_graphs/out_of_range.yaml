# expect: 8:14: error: node 'sink': parameter 'gain' value 12.5 is out of range [0, 10]
# expect: 8:26: error: node 'sink': parameter 'limits' element 2: value 9 is out of range [-5, 5]
# expect: 9:39: error: node 'count': parameter 'count' value -3 is out of range (minimum 0)
# expect: 6:3: error: node 'sink': required input 'target' (Target) is not connected
nodes:
  sink:
    plugin: t_target_sink
    params: {gain: 12.5, limits: [0, 9], device: x}
  count: {plugin: t_counter, params: {count: -3}}
  rec: {plugin: t_recorder}
edges:
  - count.value -> rec.value
