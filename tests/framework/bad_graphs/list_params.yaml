# expect: 13:52: error: node 'nan': parameter 'limits' element 2 is not a finite number
# expect: 14:53: error: node 'long': parameter 'limits' has 3 elements, expects exactly 2
# expect: 15:54: error: node 'empty': parameter 'limits' has 0 elements, expects exactly 2
# expect: 16:55: error: node 'nested': parameter 'limits' expects list of numbers; element 2 (a list) is not a number
# expect: 17:52: error: node 'inf': parameter 'limits' element 1 is not a finite number
# expect: 13:3: error: node 'nan': required input 'target' (Target) is not connected
# expect: 14:3: error: node 'long': required input 'target' (Target) is not connected
# expect: 15:3: error: node 'empty': required input 'target' (Target) is not connected
# expect: 16:3: error: node 'nested': required input 'target' (Target) is not connected
# expect: 17:3: error: node 'inf': required input 'target' (Target) is not connected
# Lists are checked like scalars: length, finite elements, element range.
nodes:
  nan: {plugin: t_target_sink, params: {device: x, limits: [1, .nan]}}
  long: {plugin: t_target_sink, params: {device: x, limits: [1, 2, 3]}}
  empty: {plugin: t_target_sink, params: {device: x, limits: []}}
  nested: {plugin: t_target_sink, params: {device: x, limits: [1, [2]]}}
  inf: {plugin: t_target_sink, params: {device: x, limits: [-.inf, 2]}}
