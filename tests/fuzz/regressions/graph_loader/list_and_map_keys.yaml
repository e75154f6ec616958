nodes:
  ? [k]
  : {plugin: null_sink}
  b: {plugin: null_sink, params: {? {m: 1} : 2}}
