$schema: "http://json-schema.org/draft-07/schema#"
description: >
  A gran study: calibrations, state points run with gran-sim (each with one or more seeds),
  gran-analyze analyses of them, gran-plot figures and a report. Names (the keys of
  calibrations, runs, analyses and figures) become file names.
type: object
additionalProperties: false
required: [study, runs]
patternProperties:
  "^x-": {description: "free for YAML anchors (x-common: &common ...), not read"}
properties:
  study:
    type: string
    minLength: 1
    description: the study's name, quoted in the report
  calibrations:
    type: object
    default: {}
    propertyNames: {$ref: "#/definitions/name"}
    additionalProperties: {$ref: "#/definitions/calibration"}
  runs:
    type: object
    minProperties: 1
    propertyNames: {$ref: "#/definitions/name"}
    additionalProperties: {$ref: "#/definitions/run"}
  analyses:
    type: object
    default: {}
    propertyNames: {$ref: "#/definitions/name"}
    additionalProperties: {$ref: "#/definitions/analysis"}
  figures:
    type: object
    default: {}
    propertyNames: {$ref: "#/definitions/name"}
    additionalProperties: {$ref: "#/definitions/figure"}
  report: {$ref: "#/definitions/report", default: {kind: none}}
  resources: {$ref: "#/definitions/resources", default: {}}
  progress:
    type: number
    minimum: 0
    default: 10
    description: >
      seconds between the progress lines (rate and ETA) that gran-sim and gran-analyze write
      into the logs of runs and analyses (their --progress); 0: a line at every update

definitions:
  name:
    type: string
    pattern: "^[A-Za-z0-9][A-Za-z0-9._-]*$"

  calibrated:
    description: the value a calibration of this name found
    type: object
    additionalProperties: false
    required: [calibrated]
    properties:
      calibrated: {type: string}

  positive: {type: number, exclusiveMinimum: 0}

  sim:
    description: gran-sim options (gran-sim --help), without --seed and -o, which the workflow sets
    type: object
    additionalProperties: false
    properties:
      particles: {type: integer, minimum: 2}
      box: {$ref: "#/definitions/positive"}
      packing: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.9069}
      restitution: {enum: [paper, constant, elastic]}
      epsilon: {type: number, minimum: 0, maximum: 1}
      beta: {$ref: "#/definitions/positive"}
      v0: {$ref: "#/definitions/positive"}
      forcing: {enum: [none, white-noise, accelerated, boltzmann]}
      kick: {oneOf: [{$ref: "#/definitions/positive"}, {$ref: "#/definitions/calibrated"}]}
      target-temperature: {$ref: "#/definitions/positive"}
      remove-drift: {type: boolean}
      acceleration: {oneOf: [{$ref: "#/definitions/positive"}, {$ref: "#/definitions/calibrated"}]}
      bath-particles: {type: integer, minimum: 1}
      bath-temperature: {oneOf: [{$ref: "#/definitions/positive"}, {$ref: "#/definitions/calibrated"}]}
      frames: {type: integer, minimum: 1}
      duration: {$ref: "#/definitions/positive"}
      collisions-per-particle: {$ref: "#/definitions/positive"}
      frame-interval: {$ref: "#/definitions/positive"}
      equilibrate: {type: number, minimum: 0}
      initial-temperature: {$ref: "#/definitions/positive"}
      collision-log: {type: [string, integer]}
      check-overlaps: {type: boolean}

  seed: {type: integer, minimum: 0, maximum: 4294967295}

  run:
    description: >
      A state point: gran-sim options and `seeds` independent runs with the seeds
      seed, seed + 1, ..., seed + seeds - 1.
    type: object
    additionalProperties: false
    required: [seed, sim]
    properties:
      seed: {$ref: "#/definitions/seed"}
      seeds: {type: integer, minimum: 1, default: 1}
      sim: {$ref: "#/definitions/sim"}

  calibration:
    description: >
      kick: a white-noise run with target-temperature in `sim`; its value is the kick gran-sim
      settled on (parameters/forcing/kick). search: runs of `sim` with `option` set, starting
      at `start`, corrected as value *= (target / T)^(1 / slope) until the steady T (second
      half of the run) is within `tolerance` of `target`, at most `trials` runs.
    type: object
    additionalProperties: false
    required: [method, seed, sim]
    properties:
      method: {enum: [kick, search]}
      seed: {$ref: "#/definitions/seed"}
      sim: {$ref: "#/definitions/sim"}
      option: {enum: [acceleration, bath-temperature, kick]}
      start: {$ref: "#/definitions/positive"}
      target: {$ref: "#/definitions/positive"}
      slope: {$ref: "#/definitions/positive", default: 1.0}
      trials: {type: integer, minimum: 1, default: 4}
      tolerance: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.02}

  options:
    description: further command-line words, after the input files
    type: array
    items: {type: [string, number]}
    default: []

  analysis:
    description: >
      gran-analyze COMMAND on every file of the listed state points (all seeds; with
      --ensemble when a state point has more than one); snapshot draws figures/NAME.png,
      the others write results/NAME.h5.
    type: object
    additionalProperties: false
    required: [command, runs]
    properties:
      command: {enum: [corr, collisions, pressure, vortex, structure, currents, snapshot]}
      runs: {type: array, minItems: 1, items: {type: string}}
      options: {$ref: "#/definitions/options", default: []}

  figure:
    description: gran-plot COMMAND on the listed analyses' result files, drawn to figures/NAME.png
    type: object
    additionalProperties: false
    required: [command, results]
    properties:
      command: {enum: [corr, collisions, pressure, vortex, structure, currents]}
      results: {type: array, minItems: 1, items: {type: string}}
      options: {$ref: "#/definitions/options", default: []}

  report:
    description: >
      paper: report.md beside the paper's numbers (needs the analyses corr, collisions,
      pressure, elastic-pressure, structure, currents (of the runs of structure, in the same
      order), vortex-white-noise, vortex-accelerated, vortex-boltzmann, vortex-elastic, the
      flow-* runs and the `kick` calibration; the Ornstein-Zernike fit of the structure
      analysis and the driven check's viscosity take the bins and shells with k up to
      `structure_fit_k_max`, in 1/sigma). flow-sweep: summary.md,
      summary.tsv and figures/flow-ratio.png, the flow-field ratio of the vortex `analyses`
      against the gran-sim option `parameter`, beside `reference`. sweep: report.md,
      report.html, sweep.tsv and figures/sweep.png, T, Z, G, the flow-field ratio and S_perp
      against the gran-sim option `parameter`, from the analyses named by `pressure`, `vortex`
      and `structure` (each of the sweep's state points). none: no report.
    type: object
    additionalProperties: false
    required: [kind]
    properties:
      kind: {enum: [paper, flow-sweep, sweep, none]}
      kick: {type: string}
      structure_fit_k_max: {$ref: "#/definitions/positive", default: 0.5}
      flow_sweep:
        description: >
          paper: the directory of a finished flow-sweep study (absolute, or relative to this
          study's directory), whose summary.md and figures/flow-ratio.png the report shows
          in its flow-field section, e.g. the Boltzmann bath's strength that gives the
          paper's 0.008 (workflow/config/boltzmann-sweep.yaml)
        type: string
      analyses: {type: array, minItems: 1, items: {type: string}}
      parameter: {type: string}
      reference: {$ref: "#/definitions/positive"}
      reference_label: {type: string, default: paper}
      pressure: {type: string}
      vortex: {type: string}
      structure: {type: string}

  resources:
    description: >
      What the rules' resources (cores, memory, time limit on a cluster) are estimated from, and
      how the analyses use cores: threads per job, and large ones split into part jobs.
    type: object
    additionalProperties: false
    properties:
      analysis_threads:
        type: integer
        minimum: 1
        description: >
          threads of each corr, structure, vortex and collisions job (gran-analyze --threads;
          on SLURM its --cpus-per-task); default: snakemake's --cores, at most 8
      split_above:
        type: number
        minimum: 0
        description: >
          a corr, structure or vortex analysis costing more than this many particle-frames
          (N x frames, summed over its files) runs as split_parts part jobs and a merge job;
          default: none is split
      split_parts: {type: integer, minimum: 2, default: 4, description: part jobs of a split analysis}
      collisions_per_second: {$ref: "#/definitions/positive", default: 2.0e+5}
      analysis_seconds_per_particle_frame: {$ref: "#/definitions/positive", default: 2.0e-5}
      bytes_per_particle: {$ref: "#/definitions/positive", default: 4096}
      time_safety_factor: {type: number, minimum: 1, default: 3}
      minimum_minutes: {type: integer, minimum: 1, default: 5}
      minimum_mb: {type: integer, minimum: 1, default: 500}
