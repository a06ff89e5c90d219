<?xml version="1.0"?>
<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <link name="${xacro.load_yaml('evil.yaml').a}"/>
</robot>
