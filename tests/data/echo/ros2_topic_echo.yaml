header:
  stamp:
    sec: 1700000000
    nanosec: 123456789
  frame_id: ''
name:
- shoulder_pan_joint
- shoulder_lift_joint
- elbow_joint
position:
- 0.0
- -1.5707963267948966
- 1.0e-05
velocity:
- 0.0
- 0.25
- -0.5
effort: []
---
header:
  stamp:
    sec: 1700000000
    nanosec: 125456789
  frame_id: ''
name:
- shoulder_pan_joint
- shoulder_lift_joint
- elbow_joint
position:
- 0.001
- -1.57
- 2.5e-07
velocity: []
effort:
- 1.0
- .nan
- .inf
---
