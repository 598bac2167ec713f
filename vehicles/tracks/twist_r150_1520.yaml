# The low-speed twisted-track case for the 1520 mm network: a small-radius curve left
# through a steep cant ramp, for the gondola cars (1520 mm). Format: railmbs.track.loader.
# Signs: railmbs.track.layout. The 1435 mm counterpart is twist_r150_1435.yaml.
#
# NO 1520 mm norm prescribes this layout as far as was found: the Нормы 1996 for 1520 mm
# cars check stability against derailment (K_уст) by calculation, not by a twisted-track
# test whose curve and twist a text read here gives [U]. The case is therefore built like
# the EN 14363 one (the smallest radius railmbs accepts, a cant ramp in the exit
# transition that twists the track under the car), with 1520 mm values where found. The
# twist: in the exit transition the outer (left) rail drops ahead of the car while the
# curve still bends, so the leading outer wheel is unloaded while it is pressed to its
# flange.
name: twist_r150_1520
description: >
  Tangent 25 m (s = -15 ... 10 m: the car starts on it, reference point at s = 0), clothoid
  transition 30 m into R = 150 m to the right with the cant rising 0 -> 60 mm (2 mm/m),
  circular curve R 150 m with 60 mm cant over 30 m, exit transition 20 m with the cant
  falling 60 -> 0 mm (twist 3 mm/m = 3 per mille) and the curvature 1/150 -> 0
  (s = 70 ... 90 m), tangent 25 m; s = -15 ... 115 m. Run it at 10 km/h (2.78 m/s) for 36 s
  (the trailing wheelset of a gondola, 5.3 m behind the reference point, leaves the exit
  transition at 34 s) with railmbs indices --norms vehicles/norms/1520_twist.yaml.
source: >
  Radius 150 m: the smallest radius railmbs accepts for 1520 mm (railmbs.track.layout.MIN_RADII,
  itself taken as for 1435 mm [U]); the 1520 mm rules for the track (Правила технической
  эксплуатации железных дорог РФ, item 45 of the text at docs.cntd.ru/document/351240235,
  read there: nominal gauge 1520 mm on R >= 350 m, 1530 mm for R 300-350 m, 1535 mm below
  R 300 m; the order's number and date were not checked) put 1535 mm on this radius: NOT
  modelled (gauge 1520 mm, the gondolas' 14 mm free play; the widening would add 15 mm of
  lateral play and move the flange contact outwards; the wheel load transfer of the twist,
  a vertical effect, should change little, not measured). Twist 3 per mille: estimated,
  because it is the EN 14363 test's twist near a 10-20 m base as commonly quoted (the same
  as twist_r150_1435.yaml, so the gauges compare) and three times the 1 per mille cant ramp
  quoted for 1520 mm lines (../shared/ANALYSES.md section 4 [U]; a steeper ramp of 2-3 per
  mille in difficult conditions is also quoted [U: no 1520 mm track standard's text read]):
  a maintenance-grade twist, not a design ramp. Cant 60 mm: estimated, because with the
  20 m ramp it gives that twist, and it is well inside the 150 mm maximum for 1520 mm
  (ANALYSES.md section 4 [U]). Entry transition 30 m (2 mm/m): estimated, shorter than the
  1435 file's to keep the run short; it twists the track the other way (the outer rail
  rises ahead), which loads the leading outer wheel. Speed 10 km/h: the low speed of the
  EN 14363 quasi-static twist test as commonly cited [U], kept for 1520 mm (no 1520 mm test
  speed found). Cant base S = 1.6 m: estimated, because the running circles of a 1520 mm
  wheelset are 1.58-1.60 m apart (as curve_r350_1520.yaml).
gauge: 1.520
start: -15.0
layout:
  cant_base: 1.6
  cant_base_source: "estimated, because the running circles of a 1520 mm wheelset are 1.58-1.60 m apart"
  sections:
    - {type: tangent, length: 25.0}
    - {type: transition, length: 30.0, direction: right, to_radius: 150.0, to_cant: 0.060}
    - {type: curve, length: 30.0, radius: 150.0, direction: right, cant: 0.060}
    - {type: transition, length: 20.0, direction: right, from_radius: 150.0, from_cant: 0.060}
    - {type: tangent, length: 25.0}
components:
  - type: perfect
