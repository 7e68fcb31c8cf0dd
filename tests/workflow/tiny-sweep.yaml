# A sweep shrunk to seconds: the Boltzmann bath's re-drawn particles per collision K = 1, 4,
# the bath temperature calibrated per K, one seed each, the flow-field ratio against K. For the
# workflow's local and SLURM tests; its numbers mean nothing.
study: tiny-sweep
progress: 0  # a progress line at every update, so that the logs of these short jobs hold some

x-common: &common {packing: 0.5, restitution: paper, forcing: boltzmann}
x-short: &short {<<: *common, particles: 200, initial-temperature: 1.05, equilibrate: 20, frames: 6,
                 frame-interval: 1}
x-flow: &flow {<<: *common, particles: 400, initial-temperature: 1.05, equilibrate: 20, frames: 8,
               frame-interval: 0.5}
x-calibration: &calibration {method: search, option: bath-temperature, start: 1.5, target: 1.05, trials: 2}

calibrations:
  bath-K1: {<<: *calibration, seed: 31, sim: {<<: *short, bath-particles: 1}}
  bath-K4: {<<: *calibration, seed: 34, sim: {<<: *short, bath-particles: 4}}

runs:
  boltzmann-K1: {seed: 1100, sim: {<<: *flow, bath-particles: 1, bath-temperature: {calibrated: bath-K1}}}
  boltzmann-K4: {seed: 1400, sim: {<<: *flow, bath-particles: 4, bath-temperature: {calibrated: bath-K4}}}
  elastic: {seed: 1500, sim: {particles: 400, packing: 0.3, restitution: elastic, forcing: none, equilibrate: 20,
                              frames: 8}}

analyses:
  vortex-K1: {command: vortex, runs: [boltzmann-K1], options: [--extent, 6, --bin, 1, --lag, 0.0]}
  vortex-K4: {command: vortex, runs: [boltzmann-K4], options: [--extent, 6, --bin, 1, --lag, 0.0]}

report:
  kind: flow-sweep
  analyses: [vortex-K1, vortex-K4]
  parameter: bath-particles
  reference: 0.008
