<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>tether_msgs</name>
  <version>0.1.0</version>
  <description>
    The ROS 2 messages of tether's own types (FollowerState, StateEstimate, Window, GroundTruth,
    SonarScan), so that a ROS 2 system can echo, record and use what a tether graph publishes.
    tether itself does not need this package: it carries the same .msg texts.
  </description>
  <maintainer email="tether@example.org">tether developers</maintainer>
  <license>See the tether repository</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <depend>std_msgs</depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
