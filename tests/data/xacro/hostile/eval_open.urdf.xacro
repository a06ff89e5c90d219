<?xml version="1.0"?>
<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <link name="$(eval open${'%c'%40}'/etc/hostname'${'%c'%41}.read${'%c'%40}${'%c'%41})"/>
</robot>
