# error: line 4: rtol is only for cvode
model: ../../../examples/models/paper_biped.yaml
duration_s: 1
integrator: {type: rk4, dt_s: 2.0e-5, rtol: 1.0e-6}
