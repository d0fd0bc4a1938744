# The paper's mode (Chen et al. 2008, Sec. 3.1: f_n = 1500 Hz, zeta = 0.005, k_n = 3e7 1/s^2) as a coupled model
# of one degree of freedom, per unit modal mass: M = 1, C = 2 zeta omega_n, K = omega_n^2, D = k_n.
# squeal-delay coupled-stability config/coupled/paper_mode.yaml --tau-max-s 0.0035 gives Table 1's crossings.
# The paper's k_n combines the contact stiffness, the friction coefficient, the modal mass and the mode's ratio of
# tangential to normal motion (Sec. 3.1, Sec. 3.4). ASSUMED split, so that the friction coefficient can be swept:
# mu = 0.3 (the paper gives 0 .. 0.6 as the usual range) and K_f = k_n / mu = 1e8 N/m per unit modal mass, all of
# the friction delayed (the paper's Eq. (1)); mu K_f = 3e7 exactly.
dof_names: [mode]
mass_kg: [[1.0]]
damping_N_s_per_m: [[94.2477796076938]]
stiffness_N_per_m: [[88826439.60980421]]
friction:
  coupling_N_per_m: [[1.0e+8]]
  coefficient: 0.3
  delayed_fraction: 1.0
