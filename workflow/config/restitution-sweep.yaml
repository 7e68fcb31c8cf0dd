# How do the correlations of a driven granular gas grow with its inelasticity? A sweep of the
# constant coefficient of restitution e = 0.6 ... 0.95 (gran-sim --restitution constant
# --epsilon E) at nu = 0.5 under white-noise forcing, the kick calibrated per e for T = 1 (so
# that every point is at one temperature and the seeds of a point share their kick, which makes
# them one ensemble), two seeds per e. It ends in report.md / report.html, sweep.tsv and
# figures/sweep.png: T, Z, G, the flow-field ratio and S_perp(k)/T with the amplitude of its
# Ornstein-Zernike fit against e, with errors from the seeds' blocks; figures/correlations.png
# draws the velocity correlations of every e.
#
# As shipped it takes a few minutes on 2 cores (N = 1762, L = 52.6 sigma, 100 frames per seed).
# To scale it up: more seeds per point (`seeds: 5` in x-seeds; the errors shrink as
# 1/sqrt(seeds)), longer runs (`frames: 1000` in x-point: errors and the flow field's noise
# shrink as 1/sqrt(frames)), a larger box (`particles: 7048` in x-point and x-calibration,
# L = 105 sigma: S_perp reaches k = 2 pi / L = 0.06/sigma, the calibration stays short), or
# more e values (a calibration, a run and an entry in x-points per value). A run's cost is its
# collisions, N/2 x (equilibrate + about 7 per sigma/v0 of recorded time at nu = 0.5, T = 1).
study: restitution-sweep

x-point: &point {particles: 1762, packing: 0.5, restitution: constant, forcing: white-noise,
                 initial-temperature: 1.0, equilibrate: 200, frames: 100, frame-interval: 1.0}
x-calibration: &calibration {particles: 1762, packing: 0.5, restitution: constant,
                             forcing: white-noise, target-temperature: 1.0, initial-temperature: 1.0,
                             equilibrate: 100, frames: 2, frame-interval: 1.0}
x-kick: &kick {method: kick, target: 1.0}
x-seeds: &seeds 2
x-points: &points [e0.60, e0.70, e0.80, e0.90, e0.95]

calibrations:
  kick-e0.60: {<<: *kick, seed: 60, sim: {<<: *calibration, epsilon: 0.60}}
  kick-e0.70: {<<: *kick, seed: 70, sim: {<<: *calibration, epsilon: 0.70}}
  kick-e0.80: {<<: *kick, seed: 80, sim: {<<: *calibration, epsilon: 0.80}}
  kick-e0.90: {<<: *kick, seed: 90, sim: {<<: *calibration, epsilon: 0.90}}
  kick-e0.95: {<<: *kick, seed: 95, sim: {<<: *calibration, epsilon: 0.95}}

runs:
  e0.60: {seed: 6000, seeds: *seeds, sim: {<<: *point, epsilon: 0.60, kick: {calibrated: kick-e0.60}}}
  e0.70: {seed: 7000, seeds: *seeds, sim: {<<: *point, epsilon: 0.70, kick: {calibrated: kick-e0.70}}}
  e0.80: {seed: 8000, seeds: *seeds, sim: {<<: *point, epsilon: 0.80, kick: {calibrated: kick-e0.80}}}
  e0.90: {seed: 9000, seeds: *seeds, sim: {<<: *point, epsilon: 0.90, kick: {calibrated: kick-e0.90}}}
  e0.95: {seed: 9500, seeds: *seeds, sim: {<<: *point, epsilon: 0.95, kick: {calibrated: kick-e0.95}}}

analyses:
  pressure: {command: pressure, runs: *points}
  vortex: {command: vortex, runs: *points, options: [--extent, 10, --bin, 1, --lag, 0.0]}
  structure: {command: structure, runs: *points}
  corr: {command: corr, runs: *points}

figures:
  # labelled by epsilon (and the calibrated kick), the parameters that differ between the points
  correlations: {command: corr, results: [corr]}

# The Ornstein-Zernike fit of S_perp(k)/T over k <= 0.5/sigma, as in the paper's study.
report: {kind: sweep, parameter: epsilon, pressure: pressure, vortex: vortex, structure: structure,
         structure_fit_k_max: 0.5}
