# A cross-machine edge goes over DDS as topic /tether/<graph>/<node>/<port>, and ROS 2 names
# have no "__". This file gives no name: its default name collapses the runs of '_' that its
# "--" and "-" become (machines_bad_ros_names), so it is the node name that is wrong.
# expect: 10:5: error: edge 'cam__left.value -> rec.value' crosses machines (node 'cam__left' on 'robot', node 'rec' on 'laptop'), so it goes over DDS as topic /tether/machines_bad_ros_names/cam__left/value, but its node name 'cam__left' has '__', which ROS 2 names may not contain; rename it
default_machine: laptop
nodes:
  cam__left: {plugin: t_counter, machine: robot}
  rec: {plugin: t_recorder}
edges:
  - cam__left.value -> rec.value
