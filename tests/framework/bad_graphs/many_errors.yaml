# Every problem is reported in one pass.
# expect: 6:3: error: node 'cam': unknown plugin 'video_sorce'
# expect: 7:39: error: node 'count': parameter 'step_ms' expects double (a number), got 'fast'
# expect: 11:5: error: edge 'count.value -> sink.target': input 'target' of node 'sink' (plugin 't_target_sink') expects Target, got test.Value
nodes:
  cam: {plugin: video_sorce}
  count: {plugin: t_counter, params: {step_ms: fast}}
  sink: {plugin: t_target_sink, params: {device: x}}
  rec: {plugin: t_recorder}
edges:
  - count.value -> sink.target
  - cam.image -> rec.hint
  - count.value -> rec.value
