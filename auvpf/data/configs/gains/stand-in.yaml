# Controller constants CHOSEN for the stand-in vehicle on parking and waypoint missions.
# The chapter prints gains only for its section 13.7 helix (configs/gains/section-13.7.yaml).
# Two of those are changed here, and why (measured, docs/controller.md "Parking" and
# "Waypoints"):
# - k1 = 0.1 instead of 0.5: u_d = k1 (d_e - delta_e) (13.42) asks for ~18 m/s at a 35 m
#   start with 0.5; the stand-in then outruns its slow attitude loop and the target ends
#   up below it (a_e -> 0), which diverged within 3 s in every parking start we tried.
# - K2 = 0.3 instead of 0.05: the orientation errors must settle before the vehicle stops
#   at the parking point or reaches a corner; with 0.05 their time constant is 20 s.
# Everything else is as printed for section 13.7, or chosen there.
k1: 0.1            # 1/s, u_d (13.42)
delta_e: 0.2       # m, u_d (13.42)
c1: 2.0            # N s/m, tau_u (13.48)
K2: [0.3, 0.3, 0.3]      # 1/s, v2d (13.55)
K3: [2.0, 2.0, 2.0]      # N m s/rad, tau_2 (13.59)
gamma_theta1: 10.0       # Gamma_1 = diag(10), (13.49)
gamma_theta2: 10.0       # Gamma_2 = diag(10), (13.49)
gamma_theta3: 10.0       # Gamma_3 = diag(10), (13.60)
gamma_theta4: 10.0       # Gamma_4 = diag(10), (13.60)
epsilon_2: [0.1, 0.1, 0.1]   # W, robust terms of tau_u (13.48), chosen
epsilon_4: [0.1, 0.1, 0.1]   # N m/s, robust terms of tau_2 (13.61), chosen
mu: 0.05                     # projection width (13.52) as a fraction of each bound, chosen
bound_spread: 0.15
initial_fraction: 0.7
