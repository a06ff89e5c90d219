<?xml version="1.0"?>
<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <link name="${[x.__class__.__mro__ for x in [1]]}"/>
</robot>
