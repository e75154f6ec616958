# expect: 4:3: error: node 'rec': required input 'value' (test.Value) is not connected; add an edge 'SOMENODE.OUTPUT -> rec.value'
nodes:
  count: {plugin: t_counter}
  rec: {plugin: t_recorder}
