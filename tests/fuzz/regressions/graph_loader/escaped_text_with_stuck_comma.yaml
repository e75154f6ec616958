,include: loop.yaml
nodes:
  p: {plu`gin: pass_throug#set clock.count=0h}
  q: {pluginþÿÿÿ: pass_throug\}
edges:
  - p.out ->0ù 