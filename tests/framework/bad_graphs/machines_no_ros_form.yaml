# An edge between machines goes over DDS, so its type needs a ROS 2 form; test.Value has none.
# expect: 9:5: error: edge 'count.value -> rec.value' crosses machines (node 'count' on 'robot', node 'rec' on 'laptop'), but its type test.Value has no ROS 2 form
default_machine: laptop
nodes:
  count: {plugin: t_counter, machine: robot}
  rec: {plugin: t_recorder}
  more: {plugin: t_recorder, machine: robot}
edges:
  - count.value -> rec.value
  - count.value -> more.value
