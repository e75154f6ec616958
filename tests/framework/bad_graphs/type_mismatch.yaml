# expect: 7:5: error: edge 'img.image -> sink.target': input 'target' of node 'sink' (plugin 't_target_sink') expects Target, got Image from output 'image' of node 'img' (plugin 't_image_source')
nodes:
  img: {plugin: t_image_source}
  sink: {plugin: t_target_sink, params: {device: /dev/null}}
edges:
  # an Image cannot feed a Target input
  - img.image -> sink.target
