# expect: 5:3: error: node name 'my node' is not a name
# expect: 6:3: error: node name 'a->b' is not a name
# expect: 7:38: error: thread of node 'count' must be a name
nodes:
  "my node": {plugin: t_counter}
  "a->b": {plugin: t_recorder}
  count: {plugin: t_counter, thread: "two words"}
