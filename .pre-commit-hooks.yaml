# pre-commit hooks of robodyn: https://pre-commit.com (see docs/ci.md)
- id: robodyn-check
  name: robodyn check
  description: Lint URDF mass properties and check the dynamics of the robots that changed.
  entry: robodyn check
  language: python
  files: \.urdf$|\.urdf\.xacro$
  types: [file]
