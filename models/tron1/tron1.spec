# Keel robot spec: LimX TRON1 point-foot biped (PF_TRON1A) — format in models/README.md.
# URDF: pointfoot_PF_TRON1A.urdf (../shared/models, never copied into this repository).
robot tron1
base floating base_Link

# Joint order = URDF file order = the sibling MJCF's <actuator> order. Armature 0.01 kg m^2 per
# joint: the sibling MJCF (xml/robot.xml) default; the URDF has no <dynamics>.
joint abad_L_Joint 0.01
joint hip_L_Joint  0.01
joint knee_L_Joint 0.01
joint abad_R_Joint 0.01
joint hip_R_Joint  0.01
joint knee_R_Joint 0.01

# Feet: the foot link origin is the centre of the 0.032 m collision sphere.
frame left_foot foot_L_Link 0 0 0
frame right_foot foot_R_Link 0 0 0
# Contact links: 0.032 m below the foot centre along the foot frame's z.
frame left_contact contact_L_Link 0 0 0
frame right_contact contact_R_Link 0 0 0
frame base base_Link 0 0 0
