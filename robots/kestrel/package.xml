<?xml version="1.0"?>
<!-- A ROS package manifest, as robot description packages ship one: package:// URIs in kestrel.urdf
     name this package, and gaitlab finds it by this file in the URDF's folder tree. -->
<package format="2">
  <name>kestrel_description</name>
  <version>0.1.0</version>
  <description>Kestrel, a kid-size humanoid written for gaitlab: URDF and STL meshes.</description>
  <maintainer email="gaitlab@example.org">gaitlab</maintainer>
  <license>MIT</license>
  <buildtool_depend>ament_cmake</buildtool_depend>
  <export><build_type>ament_cmake</build_type></export>
</package>
