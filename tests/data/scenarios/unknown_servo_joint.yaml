# error: line 7: the paper's biped has no joint 'elbow'
model: ../../../examples/models/paper_biped.yaml
duration_s: 1
integrator: {type: cvode}
servos:
  joints:
    elbow: {hold_rad: 0.1}
