# error: line 7: the floating base is not an actuated joint
model: ../../../examples/models/paper_biped.yaml
duration_s: 1
integrator: {type: cvode}
servos:
  joints:
    base: {hold_rad: 0.1}
