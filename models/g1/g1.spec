# Keel robot spec: Unitree G1 29-DoF (rev_1_0, mode 5) — format in models/README.md.
# URDF: g1_29dof.urdf (../shared/models, never copied into this repository).
robot g1
base floating pelvis

# Joint order = Unitree LowCmd/LowState motor index 0..28; armature = reflected rotor inertia
# [kg m^2]. Values: the per-motor ARMATURE_* constants used by the G1 training/deploy stacks
# (BeyondMimic whole_body_tracking robots/g1.py and NVIDIA GR00T-WholeBodyControl gear_sonic
# g1.py / policy_parameters.hpp; mjlab's G1 constants derive the same numbers with
# reflected_inertia_from_two_stage_planetary): 5020 = 0.003609725, 7520-14 = 0.010177520,
# 7520-22 = 0.025101925, 4010 = 0.00425; the ankle and waist roll/pitch joints are driven by two
# 5020 motors through a parallel linkage and get 2 x 5020.
joint left_hip_pitch_joint         0.025101925   # 7520-22
joint left_hip_roll_joint          0.025101925   # 7520-22
joint left_hip_yaw_joint           0.01017752    # 7520-14
joint left_knee_joint              0.025101925   # 7520-22
joint left_ankle_pitch_joint       0.00721945    # 2 x 5020
joint left_ankle_roll_joint        0.00721945    # 2 x 5020
joint right_hip_pitch_joint        0.025101925   # 7520-22
joint right_hip_roll_joint         0.025101925   # 7520-22
joint right_hip_yaw_joint          0.01017752    # 7520-14
joint right_knee_joint             0.025101925   # 7520-22
joint right_ankle_pitch_joint      0.00721945    # 2 x 5020
joint right_ankle_roll_joint       0.00721945    # 2 x 5020
joint waist_yaw_joint              0.01017752    # 7520-14
joint waist_roll_joint             0.00721945    # 2 x 5020
joint waist_pitch_joint            0.00721945    # 2 x 5020
joint left_shoulder_pitch_joint    0.003609725   # 5020
joint left_shoulder_roll_joint     0.003609725   # 5020
joint left_shoulder_yaw_joint      0.003609725   # 5020
joint left_elbow_joint             0.003609725   # 5020
joint left_wrist_roll_joint        0.003609725   # 5020
joint left_wrist_pitch_joint       0.00425       # 4010
joint left_wrist_yaw_joint         0.00425       # 4010
joint right_shoulder_pitch_joint   0.003609725   # 5020
joint right_shoulder_roll_joint    0.003609725   # 5020
joint right_shoulder_yaw_joint     0.003609725   # 5020
joint right_elbow_joint            0.003609725   # 5020
joint right_wrist_roll_joint       0.003609725   # 5020
joint right_wrist_pitch_joint      0.00425       # 4010
joint right_wrist_yaw_joint        0.00425       # 4010

# Operational frames: frame <name> <link> <x> <y> <z> [<roll> <pitch> <yaw>]
# The 8 sole points (shared/qp/FORMAT.md 4.2): heel +y, heel -y, toe +y, toe -y, in *_ankle_roll_link.
frame left_contact_0 left_ankle_roll_link -0.05 0.025 -0.035
frame left_contact_1 left_ankle_roll_link -0.05 -0.025 -0.035
frame left_contact_2 left_ankle_roll_link 0.12 0.03 -0.035
frame left_contact_3 left_ankle_roll_link 0.12 -0.03 -0.035
frame right_contact_0 right_ankle_roll_link -0.05 0.025 -0.035
frame right_contact_1 right_ankle_roll_link -0.05 -0.025 -0.035
frame right_contact_2 right_ankle_roll_link 0.12 0.03 -0.035
frame right_contact_3 right_ankle_roll_link 0.12 -0.03 -0.035
# Sole centres (mean of the 4 sole points).
frame left_sole left_ankle_roll_link 0.035 0 -0.035
frame right_sole right_ankle_roll_link 0.035 0 -0.035
# Hands (the rubber_hand link origins), torso and pelvis.
frame left_hand left_rubber_hand 0 0 0
frame right_hand right_rubber_hand 0 0 0
frame torso torso_link 0 0 0
frame pelvis pelvis 0 0 0
