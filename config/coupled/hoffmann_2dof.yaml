# A Hoffmann-type minimal model of mode-coupling flutter (after Hoffmann, Fischer, Allgaier and Gaul, Mech. Res.
# Commun. 29 (2002) 197-205): one mass on two springs at an angle, sliding on a belt; x1 tangential, x2 normal.
# The friction force mu N acts along x1 and the normal force N follows x2, so K_f couples x2 into x1 only.
# ASSUMED values (not the cited paper's): m = 1 kg, k11 = 1e7, k22 = 1.3e7, k12 = 2e6 N/m, k_f = 1e7 N/m,
# modal damping 20 N s/m; mu = 0.3; half the friction force acts a delay late (delayed_fraction 0.5).
# Without delay the undamped model flutters at mu* = ((k11 - k22)^2 + 4 k12^2) / (4 k12 k_f) = 0.3125.
dof_names: [tangential, normal]
mass_kg: [[1.0, 0.0], [0.0, 1.0]]
damping_N_s_per_m: [[20.0, 0.0], [0.0, 20.0]]
stiffness_N_per_m: [[1.0e+7, 2.0e+6], [2.0e+6, 1.3e+7]]
friction:
  coupling_N_per_m: [[0.0, 1.0e+7], [0.0, 0.0]]
  coefficient: 0.3
  delayed_fraction: 0.5
# The belt contact, for runs with contact separation: K_f above is its kappa t n^T (kappa = k_f, t the tangential
# DOF, n the normal one). ASSUMED: a preload of 100 N (the contact opens at x2 < -1e-5 m), and the contact's spring
# is part of k22 (the normal spring vanishes too while the contact is open).
contacts:
  - name: belt
    normal: normal
    tangential: tangential
    stiffness_N_per_m: 1.0e+7
    preload_N: 100.0
