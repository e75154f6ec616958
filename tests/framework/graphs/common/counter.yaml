nodes:
  count: {plugin: t_counter, params: {count: 5}}
