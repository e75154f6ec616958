# expect: 9:48: error: unknown queue policy 'drop-newest'; did you mean 'drop-oldest'? (allowed: block, drop-oldest, keep-latest)
# expect: 10:46: error: queue depth must be a whole number from 1 to 1000000
# expect: 11:5: error: edge 'count.value rec.value' must read 'node.port -> node.port'
# expect: 12:5: error: edge target 'rec' must be 'node.port'
nodes:
  count: {plugin: t_counter}
  rec: {plugin: t_recorder}
edges:
  - {from: count.value, to: rec.value, policy: drop-newest}
  - {from: count.value, to: rec.hint, depth: 0}
  - count.value rec.value
  - count.value -> rec
