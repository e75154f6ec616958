# expect: 7:5: error: edge 'count.valu -> rec.value': node 'count' (plugin 't_counter') has no output 'valu'; did you mean 'value'?; outputs: value (test.Value)
# expect: 8:5: error: edge 'count.value -> rec.val': node 'rec' (plugin 't_recorder') has no input 'val'; did you mean 'value'?
nodes:
  count: {plugin: t_counter}
  rec: {plugin: t_recorder}
edges:
  - count.valu -> rec.value
  - count.value -> rec.val
