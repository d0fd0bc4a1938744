# A brake disc in modal coordinates (M = I): two doublet pairs, modes of 1.8 kHz and 4.3 kHz in cos and sin
# partners, 0.2 % damping, and one pad contact.
# ASSUMED values (no measured disc): the pad's contact stiffness k_c = 2e8 N/m per unit modal mass; the pad sits a
# little off the cos partners' antinode, so both partners move under it: normal displacements at the pad
# n = (0.9, 0.3, 0.7, 0.2) and tangential (slope) participations t = (0.1, 0.25, 0.15, 0.45); the friction
# coupling K_f = k_c t n^T (rank 1, one contact). mu = 0.4, the friction fully delayed.
dof_names: [m1_cos, m1_sin, m2_cos, m2_sin]
mass_kg:
- [1.0, 0.0, 0.0, 0.0]
- [0.0, 1.0, 0.0, 0.0]
- [0.0, 0.0, 1.0, 0.0]
- [0.0, 0.0, 0.0, 1.0]
damping_N_s_per_m:
- [45.23893421169302, 0.0, 0.0, 0.0]
- [0.0, 45.23893421169302, 0.0, 0.0]
- [0.0, 0.0, 108.07078728348888, 0.0]
- [0.0, 0.0, 0.0, 108.07078728348888]
stiffness_N_per_m:
- [127910073.03811808, 0.0, 0.0, 0.0]
- [0.0, 127910073.03811808, 0.0, 0.0]
- [0.0, 0.0, 729955941.5045689, 0.0]
- [0.0, 0.0, 0.0, 729955941.5045689]
friction:
  coupling_N_per_m:
  - [18000000.0, 6000000.0, 14000000.0, 4000000.0]
  - [45000000.0, 15000000.0, 35000000.0, 10000000.0]
  - [27000000.0, 9000000.0, 21000000.0, 6000000.0]
  - [81000000.0, 27000000.0, 62999999.99999999, 18000000.0]
  coefficient: 0.4
  delayed_fraction: 1.0
