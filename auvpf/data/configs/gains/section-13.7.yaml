# Controller constants of section 13.7.
# Printed in the chapter: k1, c1, K2, K3, the adaptation gains (diag(10)) and delta_e.
k1: 0.5            # 1/s, u_d (13.42)
delta_e: 0.2       # m, u_d (13.42)
c1: 2.0            # N s/m, tau_u (13.48)
K2: [0.05, 0.05, 0.05]   # 1/s, v2d (13.55)
K3: [2.0, 2.0, 2.0]      # N m s/rad, tau_2 (13.59)
gamma_theta1: 10.0       # Gamma_1 = diag(10), (13.49)
gamma_theta2: 10.0       # Gamma_2 = diag(10), (13.49)
gamma_theta3: 10.0       # Gamma_3 = diag(10), (13.60)
gamma_theta4: 10.0       # Gamma_4 = diag(10), (13.60)
# CHOSEN, not printed in the chapter: tanh widths and projection width.
epsilon_2: [0.1, 0.1, 0.1]   # W (N m/s), robust terms of tau_u (13.48)
epsilon_4: [0.1, 0.1, 0.1]   # N m/s, robust terms of tau_2 (13.61)
mu: 0.05                     # projection width (13.52) as a fraction of each bound
# Section 13.7: parameters within +-15 % of nominal; estimates start at 70 % of nominal.
bound_spread: 0.15
initial_fraction: 0.7
