# SAC hyperparameters, paper Tables A.3 (standard tasks) and A.4 (generalization tasks).
# Read by every agent (SAC, DynSyn-SAC, SAR, DEP-RL) through agents/common/config.py: `default` first, then
# the entry under `envs` named by the registry name of the task (generalization tasks use their
# own entry if present, otherwise the entry of their standard task).
# Where upstream (the DynSyn repository, "DS"; docs/agents.md and docs/decisions.md) differs, the
# upstream value is given in a comment; the paper's value is the default.
default:
  learning_rate: 1.0e-3          # linear_schedule(0.001): lr = 1e-3 * (1 - t / total_timesteps)
  learning_rate_schedule: linear # "linear" or "constant"
  batch_size: 256
  buffer_size: 3000000           # DS: 1e6
  learning_starts: 100           # "Warmup steps"; counted in environment steps (SB3)
  gamma: 0.98                    # DS: 0.99 (SB3 default)
  # Table A.3 prints "Soft update coeff. 2". A Polyak coefficient must lie in (0, 1]; 2 is read as
  # 2e-2 (the SAR tutorial, the paper's SAR baseline, uses tau 0.02). DS itself left SB3's 0.005.
  tau: 0.02
  train_freq: 1                  # one vectorized step (n_envs transitions) per training call
  gradient_steps: 4              # per training call, as in DS
  target_update_interval: 1
  n_envs: 80
  ent_coef: auto                 # SB3 "auto": learned, initial value 1.0
  target_entropy: auto           # SB3 "auto": -dim(action space)
  net_arch: [256, 256]           # policy and both Q networks
  activation: relu
  total_timesteps: 3000000       # also the horizon of the linear learning-rate schedule
  normalize_observation: true    # VecNormalize(norm_obs=True, norm_reward=False, clip_obs=10), as DS
  clip_observation: 10.0
  normalize_reward: false
  n_workers: null                # sampler processes; null = number of usable CPU cores
  checkpoint_interval: 100000    # environment steps between checkpoints (when a checkpoint dir is set)
  checkpoint_keep: 2
  device: cpu
  # Run each vectorized step's gradient updates while the workers step the next one (the next
  # step's actions come from the policy before those updates: a lag of one vectorized step);
  # false = SB3's alternating order. With overlap the sampler has a worker per core, below the
  # learner's priority, and takes the learner's core while it waits (docs/agents.md).
  overlap: true
  # fp32 | bf16 (autocast, fp32 master weights; only on CPUs with native bf16) | auto (bf16 where
  # native, else fp32). auto since the MyoHand comparison of fp32 and bf16 (3 seeds x 2e5 steps)
  # found them indistinguishable within the seeds' SD: docs/agents.md ("Training speed").
  precision: auto
  # torch intra-op threads in the learner. The sampler's worker processes already use the cores;
  # on a 2-core machine torch's default (one thread per core) made each update ~8x slower.
  torch_threads: 1
  env_options: {}                # constructor options of the envs (e.g. {start: stand}); {} = the env's defaults
envs:
  FullBodyGait:
    net_arch: [512, 300]
    total_timesteps: 50000000
    # 3e6 transitions of a 2971-float observation and 700-float action need ~41 GiB even without
    # stored next observations (benchmarks/replay_memory.py); capped to fit a 24 GiB budget.
    buffer_size: 1500000
  OstrichRun:
    total_timesteps: 5000000
