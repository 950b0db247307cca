# Test robot spec: fixed base, a custom joint order, armature, frames with rpy.
robot arm
base fixed base_link
joint elbow    0.02
joint shoulder 0.05
joint slide    0.3
joint wrist    0.01
joint pivot    0
joint tilt     0.004
frame tool_point tool 0.03 0.01 -0.02 0.1 0.2 0.3
frame tip tip 0 0 0
frame sensor sensor 0.01 0 0
frame base base_link 0.1 0 0
