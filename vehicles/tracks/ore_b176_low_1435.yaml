# ORE B176 low-disturbance random track, one fixed realisation, ~1.5 km, 1435 mm gauge:
# the same irregularity as ore_b176_low_1520.yaml (same spectrum, band, step and seed, so
# the same rail positions sample by sample; the generator does not use the gauge, and the
# cross level is the rail height difference, whose PSD does not depend on the gauge:
# railmbs.track.spectra), on the standard-gauge track the spectrum was measured on.
# Format and formulas: railmbs.track module docstring (load with railmbs.track.load_track).
name: ore_b176_low_1435
description: >
  Random vertical profile, cross level, alignment and gauge after the ORE B176 low-disturbance
  spectrum (one-sided PSDs in m^2/(rad/m)), wavelengths 0.5-80 m, sampled every 0.05 m
  (10 samples per shortest wavelength). Covers s = -20 ... 1500 m so that a vehicle whose
  rearmost wheelset is up to 20 m behind its reference point can start at s = 0.
  Standard deviations of the generated parts (the band integrals of the PSDs): vertical 2.07 mm,
  cross level (rail height difference) 1.76 mm, alignment 1.50 mm, gauge 0.32 mm.
  Identical irregularities to ore_b176_low_1520 (same seed); only the nominal gauge differs.
source: >
  Spectrum: ORE B176 RP1 (Utrecht, 1989), as used by Claus & Schiehlen, Vehicle System Dynamics
  29 (suppl.), 1998, 538-552; coefficients A_v = 4.032e-7, A_a = 2.119e-7, A_g = 5.32e-8 m rad,
  Omega_c = 0.8246, Omega_r = 0.0206, Omega_s = 0.4380 rad/m, checked against public
  implementations only (see railmbs.track). Band 0.5-80 m as in public sum-of-cosines
  generators of this spectrum. The spectrum was measured on European standard-gauge lines,
  the gauge of this file. Seed: arbitrary, fixed for reproducibility (that of
  ore_b176_low_1520.yaml).
gauge: 1.435  # standard gauge, 4 ft 8 1/2 in: the European lines ORE B176 was measured on (railmbs.track.spectra)
start: -20.0
length: 1520.0
step: 0.05
components:
  - type: spectrum
    spectrum: ore_b176_low
    seed: 20260517
    wavelengths: [0.5, 80.0]
    parts: [vertical, cross_level, alignment, gauge]
