# The paper's mode (Chen et al. 2008, Sec. 3.1: f_n = 1500 Hz, zeta = 0.005, k_n = 3e7 1/s^2) as a coupled model
# of one degree of freedom, per unit modal mass: M = 1, C = 2 zeta omega_n, K = omega_n^2, D = k_n.
# squeal-delay coupled-stability config/coupled/paper_mode.yaml --tau-max-s 0.0035 gives Table 1's crossings.
dof_names: [mode]
mass_kg: [[1.0]]
damping_N_s_per_m: [[94.2477796076938]]
stiffness_N_per_m: [[88826439.60980421]]
delayed_stiffness_N_per_m: [[3.0e+7]]
