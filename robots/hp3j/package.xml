<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>hp3j</name>
  <version>0.2.0</version>
  <description>
    A model of the YASKAWA MOTOMAN-HP3J 6-axis arm for halfdr: hp3j.urdf and its meshes,
    referenced as package://hp3j/meshes/LINK.stl. Its dimensions beyond the published reach
    are chosen, not measured (README.md).
  </description>
  <!-- The format requires an e-mail address; .invalid is the reserved name for none. -->
  <maintainer email="maintainers@halfdr.invalid">the halfdr developers</maintainer>
  <license>BSD-3-Clause</license>
  <exec_depend>urdf</exec_depend>
  <export>
  </export>
</package>
