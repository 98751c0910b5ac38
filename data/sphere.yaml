# The sphere scene (MODEL.md §3) with its defaults: apps/sphere -options_file data/sphere.yaml
# Reduced units: lengths in r0, moduli in E (the sphere's Young's modulus).
gamma_l: 52.5        # R0 / r0 (R0 = 21 nm, r0 = 0.4 nm)
gamma_w: 11.55       # E / w0, adhesion strength
E1: 1.0              # sphere
nu1: 0.499           # rubber (MODEL.md §3); 0 is the compressible variant
E2: 1.0              # half-space block
nu2: 0.499
rigid_flat: false    # true: the reduced model, a sphere on a rigid flat with the same E*
h: 0.5               # element size at the contact, r0
fine_extent: 0.6     # radius of the zone of size h, R0
growth: 1.15         # element size ratio outside it
fine_depth: 3.0      # r0: the layer of size h; levels 3x coarser below (0: the graded tensor mesh)
block_width: 3.0     # R0
block_depth: 3.0     # R0
quadrature: 6        # contact Gauss points per element
formulation: SF        # or BF (body force; needs a cut-off, 20 r0 unless cutoff is set)
body_quadrature: 6   # BF: Gauss points per direction in a cell
kinematics: finite   # or small
projection: normal_field  # two bodies: along the normal field (continuous where segments meet: docs/theory.md) or closest (point)
lambda: 1.3          # Maugis parameter of the comparison
record_a: 0.050,0.186,0.329,0.420   # Maugis contact radii of the recorded states, R0
u_start: -5.0        # first approach, r0 (apart, before the jump-in)
ds_max: 0.25
predictor: quadratic  # or tangent, the path control before issue 19
residual_floor: true # Newton converged at the roundoff floor (false: at -snes_atol only)
corrector_atol: 1e-5 # the trace's correctors converge at this residual, E r0^2 (other solves at -snes_atol, 1e-8): the pull-off as at 1e-8 to 1e-8 (bench/results/path_control.md)
partitioner: metis
output_dir: results/sphere
