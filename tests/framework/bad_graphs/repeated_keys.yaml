# expect: 11:1: error: key 'nodes' at the top level is given twice (first at
# expect: 7:49: error: key 'count' in the params of node 'count' is given twice (first at
# expect: 8:29: error: key 'plugin' of node 'rec' is given twice (first at
# expect: 10:40: error: key 'to' in an edge is given twice (first at
# A second block or key is what YAML readers drop without a word: each is an error.
nodes:
  count: {plugin: t_counter, params: {count: 3, count: 4}}
  rec: {plugin: t_recorder, plugin: t_scale}
edges:
  - {from: count.value, to: rec.value, to: rec.value}
nodes:
  late: {plugin: t_recorder}
