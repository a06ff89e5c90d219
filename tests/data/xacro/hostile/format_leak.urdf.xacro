<?xml version="1.0"?>
<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <link name="${('{0.' + '_'*2 + 'globals' + '_'*2 + '[os].environ[HOME]' + '%c' % 125).format(xacro.load_yaml)}"/>
</robot>
