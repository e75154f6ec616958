# expect: 4:42: error: node 'img': parameter 'mode' 'infrared' is not one of: colour, grey
nodes:
  count: {plugin: t_counter}
  img: {plugin: t_image_source, params: {mode: infrared}}
  rec: {plugin: t_recorder}
edges:
  - count.value -> rec.value
