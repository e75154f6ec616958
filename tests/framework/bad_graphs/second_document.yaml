# expect: 5:1: error: a graph file holds one YAML document, but a second one starts here
nodes:
  count: {plugin: t_counter}
---
nodes:
  rec: {plugin: t_recorder}
