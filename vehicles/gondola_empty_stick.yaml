# Four-axle 1520 mm gondola car 12-132, EMPTY, with stick–slip friction in the wedges
# and the centre bowls (issue 24): the empty car of gondola_empty.yaml with the stick–
# slip elements of gondola_loaded_stick.yaml.
#
# A variant file's base has no base (railmbs/model/loader.py), so this file names the
# loaded car's file as its base, like gondola_empty.yaml, and repeats:
#
#     parameters:  gondola_empty.yaml's, each with its value, unit and source unchanged
#                  (the empty car's body mass, inertia, CoG height, wedge friction
#                  coefficient, Hertz stiffness and the drawn boxes' offsets);
#     laws:        gondola_loaded_stick.yaml's, with their numbers and sources unchanged.
#
# tests/test_stick_gondolas.py checks that both copies stay equal to their originals.
#
# Why the stick numbers are the loaded car's: they are estimates from the bogie alone.
# The wedge's stick stiffness is 10 x the spring set's k_spring and its stick damping
# 10 % of critical of the bolster (865 kg) on a side frame (570 kg); the bowl's from the
# plate's shear stiffness and radius and the bolster's J_bolster_z. None of these
# changes with the load (the spring set, bolster and side frames are the same parts);
# what changes is the friction limit T = f·N, which follows the current spring-set and
# bowl forces, about 5 times smaller empty, and phi_wedge (0.13 empty, 0.10 loaded).
#
# Runs: the equations engine by RK4 (or its implicit solver) and the exudyn engine by
# RK44 (its default for internal states; generalized-alpha when asked).
#
# Cross-check (railmbs validate, ORE B176 low, 20 m/s, 0.5 s, dt 1e-4 s, from statics):
# PASSED (worst ws1.x relative RMS 2.51e-2; b1_bolster.x and ws1-3.x beyond the 1e-2
# tolerance fall as amplitude^1.99-2.00 at a quarter of the irregularity: second order;
# b1_bolster yaw 9.7e-5 of its 7.5e-4 rad RMS).

railmbs: 1
name: gondola_empty_stick
description: >-
  Gondola car 12-132, empty (tare 24.0 t), on two 18-100 three-piece bogies, 1520 mm
  gauge, with stick-slip friction (stick stiffness, friction circle) in the wedges and
  the centre bowls instead of the regularised friction of gondola_empty.
base: gondola_loaded.yaml

parameters:
  m_body:
    value: 14390.0
    unit: kg
    source: "[RTH-12-132]: tare 24.0 t (±0.5 t) minus 2 bogies of 4805 kg [RTH-18-100]"
  J_body_x:
    value: 2.75e+4
    unit: kg·m²
    source: "est. [CALC]: shell model (underframe 8.05 t at 1.20 m, side walls 5.25 t and end walls 1.09 t at 2.60 m, from plate sizes scaled to 14.39 t); a solid box would give 1.7e4; the plates on the inside dimensions 12.75 x 2.911 x 2.365 m [RTH-12-132] (underframe at 1.20 m, walls centred at mid height 2.5975 m), parallel-axis terms about the common CoG: Jx = 2.746e4; [ZHAI-APP7] empty 14.6 t wagon: 2.66e4"
  J_body_y:
    value: 2.34e+5
    unit: kg·m²
    source: "est. [CALC]: shell model as J_body_x: 2.344e5; solid box 2.0e5; [ZHAI-APP7]: 2.66e5"
  J_body_z:
    value: 2.42e+5
    unit: kg·m²
    source: "est. [CALC]: shell model as J_body_x: 2.420e5; solid box 2.05e5; [ZHAI-APP7]: 2.84e5"
  z_body:
    value: -1.82
    unit: m
    source: "est. [CALC]: CoG 1.82 m (±0.15 m) above rail from the shell model: floor about 1.415 m above rail (top chord 3.780 m minus inside height 2.365 m [RTH-12-132])"
  phi_wedge:
    value: 0.13
    unit: "-"
    source: "[RST-18-100]: relative friction coefficient of the wedge damper 0.10-0.16 for an empty car; mid value"
  k_hertz:
    value: 9.6e+8
    unit: N/m
    source: "[CALC]: Hertz contact as in the loaded car, linearised (1.5 P/delta) at the empty static wheel load 29.4 kN (24.0 t / 8)"
  dz_body_shape:
    value: -0.57
    unit: m
    source: "centre of the body box 2.39 m above rail (gondola_loaded.yaml) from the empty CoG 1.82 m above rail: 0.57 m above it"
  dz_plate_shape:
    value: 0.917
    unit: m
    source: "centre of the centre plates 0.903 m above rail (gondola_loaded.yaml) from the empty CoG 1.82 m above rail: 0.917 m below it"

laws:
  "{name}_wedge_z_{side}":
    type: friction_circle
    friction_coefficient: $phi_wedge
    normal_link: "{name}_spring_z_{side}"
    partner: "{name}_wedge_y_{side}"
    stick_stiffness: 3.874e+7
    stick_damping: 2.3e+4
    source: "[RST-18-100] phi_wedge as in the base. stick_stiffness est.: 10 x k_spring (3.874e6 N/m), because no measured stick stiffness of the wedge was found: stuck, the wedge must lock the bolster to the side frame far more stiffly than the spring set beside it, and at 10 x the stuck mode (bolster on side frame, 53 Hz) still leaves RK4 a step above 1e-4 s. stick_damping est.: about 10 % of critical of that mode, 2·0.1·sqrt(3.874e7 N/m × 343.6 kg) = 2.3e4 N·s/m, 343.6 kg the bolster (865 kg) and a side frame (570 kg) in series"
  "{name}_wedge_y_{side}":
    type: friction_circle
    friction_coefficient: $phi_wedge
    normal_link: "{name}_spring_z_{side}"
    partner: "{name}_wedge_z_{side}"
    stick_stiffness: 3.874e+7
    stick_damping: 2.3e+4
    source: "the partner of {name}_wedge_z_{side} in the same friction circle (the same numbers, see there); the lateral rubbing of the column face, as in the base"
  "{name}_bowl_yaw_{side}":
    type: stick_slip
    friction_coefficient: $f_bowl_yaw
    normal_link: "{name}_bowl_z_{side}"
    stick_stiffness: 2.8e+5
    stick_damping: 2.0e+3
    source: "f_bowl_yaw as in the base (moment per newton of bowl load, m). stick_stiffness est.: the bowl's shear stiffness k_bowl_shear (5.0e7 N/m) spread over the 0.150 m plate radius [RTH-18-100] as a disc in torsion, k·R²/2 = 5.6e5 N·m/rad, half per half-contact, because no measured torsional stiffness of the centre plate was found. stick_damping est.: about 10 % of critical of the bolster turning on it, 2·0.1·sqrt(2.8e5 N·m/rad × 360 kg·m²) = 2.0e3 N·m·s/rad, 360 kg·m² the bolster's J_bolster_z"
