nodes:
  a: {plugin: null_sink, params: {x: &a [*a]}}
