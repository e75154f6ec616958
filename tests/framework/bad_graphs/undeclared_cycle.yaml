# expect: error: cycle
# expect: is not declared; if it is feedback, mark one of its edges 'delayed: true'
nodes:
  count: {plugin: t_counter}
  join: {plugin: t_join_exact}
  double: {plugin: t_scale}
edges:
  - count.value -> join.a
  - join.sum -> double.in
  - double.out -> join.b
