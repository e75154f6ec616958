# expect: 9:5: error: edge 'loop.out -> loop.in' is delayed, but input 'in' of plugin 't_scale' triggers processing; a feedback edge must end on an input declared latest()
nodes:
  count: {plugin: t_counter}
  rec: {plugin: t_recorder}
  loop: {plugin: t_scale}
edges:
  - count.value -> rec.value
  # feedback must go to a latest() input such as rec.hint
  - {from: loop.out, to: loop.in, delayed: true}
