# expect: error: YAML syntax
nodes:
  a: {plugin: t_counter
  b: {plugin: t_recorder}
