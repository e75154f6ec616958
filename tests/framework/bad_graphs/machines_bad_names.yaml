# Machine and graph names go into DDS topic names: no spaces, no '-'.
# expect: 6:7: error: 'name' names the graph in DDS topics
# expect: 7:18: error: 'default_machine' must be a machine name
# expect: 9:39: error: machine of node 'count' must be a machine name
# expect: 10:12: error: an entry of 'machines' must be a machine name
name: "my graph"
default_machine: [a, b]
nodes:
  count: {plugin: t_counter, machine: "the robot"}
machines: [lap-top]
