# error: line 7: cvode takes no dt_s
model: ../../../examples/models/paper_biped.yaml
duration_s: 1
integrator:
  type: cvode
  rtol: 1.0e-6
  dt_s: 1.0e-4
