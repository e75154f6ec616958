# expect: 3:1: error: unknown top-level key 'node'; did you mean 'nodes'? (allowed: include, nodes, edges, defaults, description, name, machines, default_machine)
# expect: 5:30: error: unknown key 'param' in node 'count' (allowed: plugin, params, thread, machine)
node: {}
nodes:
  count: {plugin: t_counter, param: {count: 3}}
  rec: {plugin: t_recorder}
edges:
  - count.value -> rec.value
