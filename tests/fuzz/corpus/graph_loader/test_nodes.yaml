nodes:
  a: {plugin: t_counter, params: {count: 3, step_ms: 2.5, offset_ms: -1, rate_hz: 0}}
  b: {plugin: t_counter, params: {count: 3}}
  s: {plugin: t_scale, params: {factor: 2}}
  j: {plugin: t_join_approx}
  r: {plugin: t_recorder}
  img: {plugin: t_image_source}
  tgt: {plugin: t_target_sink}
edges:
  - a.value -> s.in
  - s.out -> j.a
  - b.value -> j.b
  - {from: j.out, to: r.in, delayed: false}
