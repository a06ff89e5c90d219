<?xml version="1.0"?>
<package format="3">
  <name>mesharm_description</name>
  <version>0.1.0</version>
  <description>A small arm with STL, OBJ and COLLADA meshes, for robodyn's tests</description>
  <maintainer email="dev@example.com">dev</maintainer>
  <license>BSD-3-Clause</license>
</package>
