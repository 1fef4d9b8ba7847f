<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>turboshaft_ros</name>
  <version>0.2.0</version>
  <description>The turboshaft node graph for a machine with ROS 2 Jazzy: engine_plant (host), adaptive_model (slave), recorder, and a launch file.</description>
  <maintainer email="turboshaft@example.org">turboshaft developers</maintainer>
  <license>Apache-2.0</license>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>turboshaft_interfaces</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
