# The paper's planar biped, with the dimensions fixed in docs/paper_biped.md.
# The format is described in docs/model_format.md. Units are in the key names (SI, radians).
#
# Frame and sign conventions (the whole project uses these):
#   - Sagittal plane x-z: x forward, z up. Gravity 9.81 m/s^2 acts along -z. Ground: z = 0.
#   - Every angle is a rotation about +y (y points to the robot's left), right-hand rule:
#     a positive angle turns +x toward -z.
#       positive hip   = the leg swings backward (extension)
#       positive knee  = the shank bends backward (flexion)
#       positive ankle = the toe turns down (plantarflexion)
#   - Each body's frame has its origin at the joint that carries it; its axes are the world's
#     when every angle is zero. Points, centres of mass and shapes are (x, z) in that frame.
#   - The floating base is the pelvis: q[0:3] = (x_hip, z_hip, pitch), the world position of
#     the hip point (the bottom of the pelvis, where both hips sit) and the pelvis pitch.
#   - All angles are zero when the robot stands straight with flat feet; standing on the
#     ground then puts the hip point at z_hip = 0.85 m (0.05 foot + 0.40 calf + 0.40 thigh).
#
# q = [x_hip, z_hip, pitch, hip_l, knee_l, ankle_l, hip_r, knee_r, ankle_r]  (nq = 9)
# Inertias are about the centre of mass, slender links m*L^2/12, the foot a 0.25 x 0.05 box
# m*(a^2+b^2)/12, written to full double precision. Total mass 37 kg, height 1.45 m.
# Joint ranges (limits_rad) are a human's, a little wider; bipedsim gait refuses a plan outside
# them (docs/paper_biped.md, "Joint ranges", gives the reason for each number).
name: paper_biped
gravity_mps2: 9.81

bodies:
  - name: pelvis                  # "hips" (paper): 5 kg, 0.10 m tall, frame at its bottom
    mass_kg: 5
    com_m: [0, 0.05]
    inertia_kgm2: 0.004166666666666667      # 5 * 0.10^2 / 12
    shape: {type: box, center_m: [0, 0.05], size_m: [0.10, 0.10]}
  - name: torso                   # 10 kg (paper), 0.50 m, frame at the pelvis top
    mass_kg: 10
    com_m: [0, 0.25]
    inertia_kgm2: 0.20833333333333334       # 10 * 0.50^2 / 12
    shape: {type: box, center_m: [0, 0.25], size_m: [0.12, 0.50]}
  - name: thigh_l                 # 5 kg (paper), 0.40 m, frame at the hip
    mass_kg: 5
    com_m: [0, -0.2]
    inertia_kgm2: 0.06666666666666667       # 5 * 0.40^2 / 12
    shape: {type: segment, from_m: [0, 0], to_m: [0, -0.4], radius_m: 0.03}
  - name: calf_l                  # 5 kg (paper), 0.40 m, frame at the knee
    mass_kg: 5
    com_m: [0, -0.2]
    inertia_kgm2: 0.06666666666666667       # 5 * 0.40^2 / 12
    shape: {type: segment, from_m: [0, 0], to_m: [0, -0.4], radius_m: 0.025}
  - name: foot_l                  # 1 kg (paper), sole 0.25 m, ankle height 0.05 m, frame at the ankle
    mass_kg: 1
    com_m: [0.075, -0.025]
    inertia_kgm2: 0.005416666666666667      # 1 * (0.25^2 + 0.05^2) / 12
    shape: {type: box, center_m: [0.075, -0.025], size_m: [0.25, 0.05]}
  - name: thigh_r
    mass_kg: 5
    com_m: [0, -0.2]
    inertia_kgm2: 0.06666666666666667       # 5 * 0.40^2 / 12
    shape: {type: segment, from_m: [0, 0], to_m: [0, -0.4], radius_m: 0.03}
  - name: calf_r
    mass_kg: 5
    com_m: [0, -0.2]
    inertia_kgm2: 0.06666666666666667       # 5 * 0.40^2 / 12
    shape: {type: segment, from_m: [0, 0], to_m: [0, -0.4], radius_m: 0.025}
  - name: foot_r
    mass_kg: 1
    com_m: [0.075, -0.025]
    inertia_kgm2: 0.005416666666666667      # 1 * (0.25^2 + 0.05^2) / 12
    shape: {type: box, center_m: [0.075, -0.025], size_m: [0.25, 0.05]}

joints:
  - name: base                    # floating base: free in the sagittal plane (paper)
    type: planar
    parent: world
    child: pelvis
    coordinates: [x_hip, z_hip, pitch]
  - name: torso_weld              # torso welded on the pelvis top (paper)
    type: weld
    parent: pelvis
    child: torso
    origin_m: [0, 0.10]
  - name: hip_l                   # both hips at the hip point, the pelvis bottom
    type: revolute
    parent: pelvis
    child: thigh_l
    limits_rad: [-2.0, 0.5]       # flexion (leg forward) 115 deg, extension 29 deg
  - name: knee_l                  # at the thigh bottom
    type: revolute
    parent: thigh_l
    child: calf_l
    origin_m: [0, -0.4]
    limits_rad: [-0.05, 2.4]      # 3 deg past straight, flexion 137 deg
  - name: ankle_l                 # at the calf bottom
    type: revolute
    parent: calf_l
    child: foot_l
    origin_m: [0, -0.4]
    limits_rad: [-0.6, 0.9]       # dorsiflexion (toe up) 34 deg, plantarflexion 52 deg
  - name: hip_r
    type: revolute
    parent: pelvis
    child: thigh_r
    limits_rad: [-2.0, 0.5]
  - name: knee_r
    type: revolute
    parent: thigh_r
    child: calf_r
    origin_m: [0, -0.4]
    limits_rad: [-0.05, 2.4]
  - name: ankle_r
    type: revolute
    parent: calf_r
    child: foot_r
    origin_m: [0, -0.4]
    limits_rad: [-0.6, 0.9]

# Three contact points per foot on the sole (z = -0.05 below the ankle); the paper's friction
# acts at the centre point only.
points:
  - {name: heel_l, body: foot_l, position_m: [-0.05, -0.05]}
  - {name: center_l, body: foot_l, position_m: [0.075, -0.05], friction: true}
  - {name: toe_l, body: foot_l, position_m: [0.20, -0.05]}
  - {name: heel_r, body: foot_r, position_m: [-0.05, -0.05]}
  - {name: center_r, body: foot_r, position_m: [0.075, -0.05], friction: true}
  - {name: toe_r, body: foot_r, position_m: [0.20, -0.05]}
