# Sphere scene (MODEL.md §3) in reduced units r0 = 1, E = 1, for apps/maugis:
#   apps/maugis -options_file data/maugis_sphere.yaml -output_dir results/maugis
# PETSc 3.18 reads YAML through -options_file when the name ends in .yaml.
r0: 1.0          # equilibrium spacing of the law (length unit)
gamma_l: 52.5    # R = gamma_l r0 (sphere of 21 nm, r0 = 0.4 nm)
E1: 1.0          # sphere
nu1: 0.0
E2: 1.0          # deformable half-space of the same modulus: E* = 1/2
nu2: 0.0
gamma_w: 11.55   # w0 = E1/gamma_w; dgamma = pi w0 r0 15^(1/3)/8
lambda: 1.3      # the fitted Maugis parameter of the comparison (the law implies ~2.07)
a_list: [0.050, 0.186, 0.329, 0.420]   # contact radii a/R of the pressure profiles
n_samples: 400
n_r: 300
