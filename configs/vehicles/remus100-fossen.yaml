# REMUS 100 as a full model: a coupled mass matrix, hull lift and drag, cross-flow drag, fins and a propeller.
# The model of T. I. Fossen, Handbook of Marine Craft Hydrodynamics and
# Motion Control, 2nd ed., Wiley 2021, section 8.4.2, as implemented in
# PythonVehicleSimulator (PVS): github.com/cybergalactic/PythonVehicleSimulator, commit
# c717e073d7a839dcb5956cf20c595132f1fa249a, src/python_vehicle_simulator/vehicles/remus100.py
# ("remus100.py:N" below is its line N) with lib/gnc.py. Plant kind `torpedo`
# (auvpf/plants/torpedo.py), schema auvpf/config/torpedo.py. SI units.
#
# Every number is PVS's; "PUBLISHED" marks a modelling choice of the published model that
# auvpf keeps as it is, even where another would be defensible (docs: the choices block).
# Derived values, for checking (tests/test_torpedo_plant.py recomputes them):
#   a = 0.8 m, b = 0.095 m; m = 4/3 pi rho a b^2 = 31.029 kg (PVS's docstring says 31.9);
#   W = B = 304.40 N; Ix = 0.11202, Iy = Iz = 4.0278 kg m^2 about the CG; Lamb's
#   k1 = 0.027036, k2 = 0.94870, k' = 0.85065; diag M = (31.868, 60.467, 60.467, 0.15803,
#   7.4664, 7.4540), coupling M(1,5) = M(5,1) = m z_g = 0.62059 kg m, M(2,4) = M(4,2) = -0.62059;
#   S = 0.2128 m^2, CD_0 = 0.055960; w_roll = 6.2067, w_pitch = 0.90299 rad/s.
plant: torpedo
name: REMUS 100 (Fossen 2021, sec. 8.4.2; PythonVehicleSimulator)
source: >-
  T. I. Fossen (2021), Handbook of Marine Craft Hydrodynamics and Motion Control, 2nd ed.,
  sec. 8.4.2; PythonVehicleSimulator c717e07 vehicles/remus100.py, lib/gnc.py; B. Allen,
  W. S. Vorus, T. Prestero (2000), Propulsion system performance enhancements on REMUS
  AUVs, OCEANS 2000 (drag Cd, propeller).
water:
  density: 1026             # kg/m^3, remus100.py:83 (also hard-coded in gnc.forceLiftDrag, crossFlowDrag)
  gravity: 9.81             # m/s^2, remus100.py:84
hull:
  length: 1.6               # m, remus100.py:110
  diameter: 0.19            # m, remus100.py:111
  planform_area_factor: 0.7 # -, PUBLISHED: S = 0.7 L D, "70% of rectangle L * diam" (remus100.py:138)
  drag_coefficient: 0.42    # -, Cd on pi b^2, "from Allen et al. (2000)" (remus100.py:147); CD_0 = Cd pi b^2 / S
  oswald_efficiency: 0.7    # -, PUBLISHED: gnc.forceLiftDrag (gnc.py:307); span = D, linear lift (no stall blend)
mass:
  rigid_body:
    kind: spheroid          # PUBLISHED: m, Ix, Iy = Iz of the spheroid a = L/2, b = D/2 (remus100.py:151-154)
  cg: [0.0, 0.0, 0.02]      # m, CG 2 cm below the CO (remus100.py:141)
  cb: [0.0, 0.0, 0.0]       # m, CB at the CO (remus100.py:142)
  buoyancy: neutral         # PUBLISHED: B = W (remus100.py, self.B = self.W)
added_mass:
  kind: lamb                # PUBLISHED: Lamb's k-factors of the spheroid, M_A diagonal at the CO (remus100.py:166-178)
  roll_ratio: 0.3           # -, r44: A44 = 0.3 Ix (remus100.py:164)
damping:                    # linear, from time constants and damping ratios (remus100.py:203-208, 340-347)
  surge_time_constant: 20   # s
  sway_time_constant: 20    # s
  heave_time_constant: 20   # s, PUBLISHED: T_heave = T_sway "for a cylinder-shaped AUV"
  roll_damping_ratio: 0.3   # -
  pitch_damping_ratio: 0.8  # -
  yaw_time_constant: 1      # s
crossflow:
  # Hoerner's curve as digitized in gnc.Hoerner, at B/(2T) = 0.5 (the circle: PVS calls
  # crossFlowDrag(L, diam, diam, nu_r), remus100.py:353), linear between its points
  # (0.4933, 1.2108) and (0.5585, 1.0836): 1.1977288343558283.
  cd_2d: 1.1977288343558283 # -
fins:
  rudder:
    area_each: 0.00665      # m^2, S_fin (remus100.py:190)
    count: 2                # -, A_r = 2 S_fin (remus100.py:194)
    cl_delta: 0.5           # 1/rad, CL_delta_r (remus100.py:193)
    position: [-0.8, 0.0, 0.0]  # m, x_r = -a (remus100.py:195), on the centre line
    limit_deg: 15           # deg, deltaMax_r (remus100.py:125)
    time_constant: 0.1      # s, T_delta (remus100.py:128)
  stern:
    area_each: 0.00665      # m^2, S_fin (remus100.py:190)
    count: 2                # -, A_s = 2 S_fin (remus100.py:199), "double"
    cl_delta: 0.7           # 1/rad, CL_delta_s (remus100.py:198)
    position: [-0.8, 0.0, 0.0]  # m, x_s = -a (remus100.py:200)
    limit_deg: 15           # deg, deltaMax_s (remus100.py:126)
    time_constant: 0.1      # s, T_delta (remus100.py:128)
propeller:
  diameter: 0.14            # m, D_prop, "5.5 inches" (remus100.py:285)
  thrust_deduction: 0.1     # -, t_prop (remus100.py:286)
  wake_fraction: 0.056      # -, Va = 0.944 U, Allen et al. (2000) (remus100.py:288)
  kt_0: 0.4566              # -, Wageningen B-series, 3 blades, BAR 0.718, P/D 1, J = 0 (remus100.py:296)
  kq_0: 0.0700              # -, (remus100.py:297)
  j_max: 0.6632             # -, 0.944 x 2.5 / (0.14 x 1525/60) (remus100.py:291)
  kt_j_max: 0.1798          # -, at J_max (remus100.py:299)
  kq_j_max: 0.0312          # -, at J_max (remus100.py:300)
  limit_rpm: 1525           # rpm, nMax: 2.5 m/s in still water (remus100.py:127)
  time_constant: 1.0        # s, T_n (remus100.py:129)
choices:                    # all PUBLISHED (the schema's defaults); departures are named options
  roll_torque_factor: 0.1   # PUBLISHED: K_prop / 10, "scaled down by a factor of 10 to match exp. results" (remus100.py:377)
  advance_speed: ground     # PUBLISHED: Va = 0.944 U with U = |nu1|, the speed over ground, not through the water (remus100.py:288)
  crossflow_strips: 20      # PUBLISHED: n = 20, dx = L/20 (gnc.py:213-215)
  crossflow_rule: pvs_endpoints  # PUBLISHED: 21 stations -L/2 ... L/2 each weighted L/20, i.e. over 1.05 L (gnc.py:222)
  crossflow_vertical: false # PUBLISHED: cross-flow in sway and yaw only (gnc.crossFlowDrag returns [0, Yh, 0, 0, 0, Nh])
  munk_terms: zeroed        # PUBLISHED: C_A(5,1), (1,5), (5,3), (3,5), (6,1), (1,6), (6,2), (2,6) = 0 (remus100.py:327-334)
  damping_fade_rate: 3.0    # PUBLISHED: D11, D22 times exp(-3 U_r) (remus100.py:349-350); heave not faded
  current_frame: yaw_only   # PUBLISHED: nu_c = (V_c cos(beta_c - psi), V_c sin(beta_c - psi), 0), nu_c' = (r v_c, -r u_c, 0)
