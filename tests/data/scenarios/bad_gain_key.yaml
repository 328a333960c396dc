# error: line 7: 'kq' is not a gain (kp, kd, ki)
model: ../../../examples/models/paper_biped.yaml
duration_s: 1
integrator: {type: cvode}
servos:
  gains:
    kq: 300
