# Limits for the low-speed twisted-track case on the 1520 mm network as railmbs uses them,
# for runs through vehicles/tracks/twist_r150_1520.yaml (per curve section: the curve_*
# indices of railmbs.analysis.curveindices). Format: railmbs.analysis.norms.
#
# NONE of these values was read in the text of a 1520 mm norm. The 1520 mm practice found
# (Нормы для расчёта и проектирования вагонов железных дорог МПС колеи 1520 мм
# (несамоходных), ГосНИИВ-ВНИИЖТ 1996; GOST 33211-2014) judges safety against derailment by
# the coefficient of stability K_уст = Nadal's (tg β − μ)/(1 + μ tg β) divided by Y/Q of the
# climbing wheel, with a permitted minimum; no 1520 mm twisted-track test with its own
# ΔQ/Q0 limit was found, so the unloading limit below is EN 14363's, for comparison.
# Every limit is `confirmed: false`.
railmbs_norms: 1
name: 1520_twist
title: "1520 mm practice (Нормы 1996 / GOST 33211-2014 K_уст) for the twisted-track case, and EN 14363's ΔQ/Q0 for comparison (as quoted, not confirmed)"
source: "../shared/ANALYSES.md §2 [U]; vehicles/norms/1520_freight.yaml; vehicles/norms/en14363_twist.yaml"
limits:
  curve_k_ust:
    limit: 1.3
    sense: min
    flange_angle_deg: 60.0
    friction: 0.30
    clause: "Нормы 1996 §3 / GOST 33211-2014 §5.1.6 (coefficient of stability against derailment, permitted minimum), applied per curve section of the twisted track"
    confirmed: false
    source: "as k_ust in 1520_freight.yaml: 1.3 for running in most sources (1.2 or 1.4 elsewhere) [U]; β = 60° (GOST 10791 unworn wheel) and μ = 0.30 at the flange (GOST 33211 §5.1.6) are [V] in ANALYSES.md §2"
    note: "with β 60° and μ 0.30 the Nadal term is 0.942, so K_уст >= 1.3 means Y/Q <= 0.725 on the climbing wheel; railmbs divides by the 99.85 % percentile of each section's 2 m sliding mean of Y/Q"
  curve_y_q:
    limit: 0.942
    clause: "Nadal's limit (tg β − μ)/(1 + μ tg β) for β = 60°, μ = 0.30 (the flange climbing point itself, K_уст = 1), the quantity the 1520 mm K_уст is built on"
    confirmed: false
    source: "ANALYSES.md §2: 0.942 for β 60°, μ 0.30 [D: derived from Nadal's formula]; β and μ as curve_k_ust"
  curve_wheel_unloading:
    limit: 0.6
    clause: "EN 14363:2016 §4.1 / §6.1 (safety against derailment on twisted track, ΔQ/Q0 <= 0.6), as quoted in ANALYSES.md §2: NOT a 1520 mm limit (none found), kept for comparison with twist_r150_1435"
    confirmed: false
    source: "ANALYSES.md §2 [U]"
