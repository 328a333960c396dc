# error: line 3: the model file does not exist
duration_s: 1
model: no_such_model.yaml
integrator: {dt_s: 1.0e-3}
