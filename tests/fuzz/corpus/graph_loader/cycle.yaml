include: loop.yaml
nodes:
  p: {plugin: pass_through}
  q: {plugin: pass_through}
edges:
  - p.out -> q.in
  - {from: q.out, to: p.in, delayed: true}
#file loop.yaml
include: main.yaml
---
second: document
