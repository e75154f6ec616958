include: common/counter.yaml
nodes:
  double: {plugin: t_scale}
  rec: {plugin: t_recorder}
edges:
  - count.value -> double.in
  - double.out -> rec.value
