# The paper's study (Bizon et al. 1999): the white-noise box-size study in the paper's four
# boxes (L = 52.6 ... 420.8, N = 1762 ... 112768), the elastic hard-disk check and the four
# flow-field runs at T = 1.05.
#
# The largest box is one run of 3000 frames. Its slowest shear flows relax over 1 / (nu k^2),
# about 260 sigma/v0 at k = 2 pi / L with the nu of its current decay, so T wanders between 33
# and 36 on that time scale and the blocking check of its errors needs blocks of about
# 500 sigma/v0 or more. Independent seeds (`seeds: 4`, run side by side; the box analyses then
# get the files with --ensemble) are the alternative only if each seed holds such a block after
# its transient.
study: full

x-common: &common {packing: 0.5, restitution: paper}
x-box: &box
  <<: *common
  forcing: white-noise
  kick: {calibrated: kick-T30}
  initial-temperature: 30
  equilibrate: 2000
  frame-interval: 1.0
  collision-log: auto
x-flow: &flow {<<: *common, particles: 28192, initial-temperature: 1.05, equilibrate: 3000, frames: 200,
               frame-interval: 0.5}
x-short: &short {<<: *common, particles: 1762, initial-temperature: 1.05, equilibrate: 100, frames: 20,
                 frame-interval: 1}
x-lags: &vortex [--extent, 10, --bin, 1, --lag, 0.0, 0.5, 1.0, 2.0, 4.0]

calibrations:
  # one kick for every box, found for T = 30 in the smallest one (the paper's T varies 28-32)
  kick-T30:
    method: kick
    target: 30
    seed: 11
    sim: {<<: *common, particles: 1762, forcing: white-noise, target-temperature: 30,
          initial-temperature: 30, equilibrate: 50, frames: 2, frame-interval: 1}
  acceleration:
    {method: search, option: acceleration, start: 1.0, target: 1.05, slope: 1.0, seed: 21,
     sim: {<<: *short, forcing: accelerated}}
  bath-temperature:
    {method: search, option: bath-temperature, start: 1.5, target: 1.05, slope: 1.0, seed: 22,
     sim: {<<: *short, forcing: boltzmann}}

runs:
  box-L52.6: {seed: 100, sim: {<<: *box, particles: 1762, frames: 1200}}
  box-L105.2: {seed: 101, sim: {<<: *box, particles: 7048, frames: 1200}}
  box-L210.4: {seed: 102, sim: {<<: *box, particles: 28192, frames: 1200}}
  box-L420.8: {seed: 103, sim: {<<: *box, particles: 112768, frames: 3000}}
  flow-white-noise: {seed: 201, sim: {<<: *flow, forcing: white-noise, target-temperature: 1.05}}
  flow-accelerated: {seed: 202, sim: {<<: *flow, forcing: accelerated, acceleration: {calibrated: acceleration}}}
  flow-boltzmann: {seed: 203, sim: {<<: *flow, forcing: boltzmann, bath-temperature: {calibrated: bath-temperature}}}
  flow-elastic: {seed: 204, sim: {<<: *flow, restitution: elastic, forcing: none}}
  elastic-check:
    {seed: 301, sim: {<<: *common, particles: 4096, restitution: elastic, forcing: none, equilibrate: 50,
                      frames: 400, frame-interval: 1}}

x-boxes: &boxes [box-L52.6, box-L105.2, box-L210.4, box-L420.8]
analyses:
  corr: {command: corr, runs: *boxes}
  collisions: {command: collisions, runs: *boxes}
  # --blocks auto: errors from the shortest blocks that pass the blocking check (the largest
  # boxes correlate over hundreds of sigma/v0, longer than a tenth of a run)
  pressure: {command: pressure, runs: *boxes,
             options: [--blocks, auto, --fit, --fit-range, all, --fit-range, largest=3, --l0, 52]}
  elastic-pressure: {command: pressure, runs: [elastic-check]}
  structure: {command: structure, runs: *boxes}
  # the time correlations of the momentum density and the shear viscosity nu(k) of their decay
  currents: {command: currents, runs: *boxes, options: [--max-lag, 100]}
  vortex-white-noise: {command: vortex, runs: [flow-white-noise], options: *vortex}
  vortex-accelerated: {command: vortex, runs: [flow-accelerated], options: *vortex}
  vortex-boltzmann: {command: vortex, runs: [flow-boltzmann], options: *vortex}
  vortex-elastic: {command: vortex, runs: [flow-elastic], options: *vortex}
  fig6-snapshot-white-noise: {command: snapshot, runs: [flow-white-noise], options: [--frame, -1]}
  fig6-snapshot-elastic: {command: snapshot, runs: [flow-elastic], options: [--frame, -1]}

figures:
  fig1-correlations: {command: corr, results: [corr]}
  fig2-G-vs-L: {command: pressure, results: [pressure]}
  fig3-collision-velocities: {command: collisions, results: [collisions]}
  fig4-flow-fields:
    command: vortex
    results: [vortex-white-noise, vortex-accelerated, vortex-boltzmann, vortex-elastic]
    options: [--labels, white-noise, accelerated, boltzmann, elastic]
  fig5-close-up:
    command: vortex
    results: [vortex-white-noise, vortex-elastic]
    options: [--labels, white noise, elastic, --closeup, 0, 5, 0, 5, --background, vorticity]
  fig7-structure: {command: structure, results: [structure], options: [--logx, --logy]}
  fig8-currents: {command: currents, results: [currents]}

# The Ornstein-Zernike fit of S_perp(k)/T takes k <= 0.5/sigma, where S_perp rises steeply above T
# (the form leaves chi^2/dof of several with k up to 1/sigma, of order 1 up to 0.5/sigma).
report: {kind: paper, kick: kick-T30, structure_fit_k_max: 0.5}
