nodes:
  a: {plugin: null_sink, params: {x: &a [*a]}}
  b: {plugin: tick_source, params: {count: 1e400, rate_hz: -.inf}}
  ? [k]
  : {plugin: null_sink}
