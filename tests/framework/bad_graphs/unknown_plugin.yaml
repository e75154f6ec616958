# expect: 4:3: error: node 'count': unknown plugin 't_countr'; did you mean 't_counter'?
# expect: `tether plugins` lists the loaded plugins
nodes:
  count: {plugin: t_countr}
  rec: {plugin: t_recorder}
edges:
  - count.value -> rec.value
