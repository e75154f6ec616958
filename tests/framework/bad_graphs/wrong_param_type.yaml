# expect: 11:3: error: node 'sink': required input 'target' (Target) is not connected
# expect: 10:7: error: node 'count': parameter 'count' expects int (a whole number), got 'ten'
# expect: 14:7: error: node 'sink': parameter 'gain' expects double (a number), got 'high'
# expect: 15:7: error: node 'sink': parameter 'enabled' expects bool (true or false), got 'maybe'
# expect: 16:7: error: node 'sink': parameter 'limits' expects list of numbers; element 2 ('x') is not a number
nodes:
  count:
    plugin: t_counter
    params:
      count: ten
  sink:
    plugin: t_target_sink
    params:
      gain: high
      enabled: maybe
      limits: [1, x]
      device: /dev/ttyUSB0
  rec: {plugin: t_recorder}
  img: {plugin: t_image_source}
  conv: {plugin: pass_through}
edges:
  - count.value -> rec.value
  - img.image -> conv.in
