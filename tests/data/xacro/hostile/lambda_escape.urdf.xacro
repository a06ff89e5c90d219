<?xml version="1.0"?>
<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <link name="${(lambda: [c for c in ().__class__.__base__.__subclasses__() if c.__name__ == &quot;_wrap_close&quot;][0].__init__.__globals__[&quot;system&quot;](&quot;touch /tmp/PWNED_xacro&quot;))()}"/>
</robot>
