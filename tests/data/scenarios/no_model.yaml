# error: the model key is missing (reported at the top map, line 2)
duration_s: 1
integrator: {dt_s: 1.0e-3}
