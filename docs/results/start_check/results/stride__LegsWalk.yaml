schema_version: 3
agent: sac
agent_config_hash: 77f799371ea4
agent_config:
  learning_rate: 0.001
  learning_rate_schedule: linear
  batch_size: 256
  buffer_size: 3000000
  learning_starts: 100
  gamma: 0.98
  tau: 0.02
  train_freq: 1
  gradient_steps: 4
  target_update_interval: 1
  n_envs: 80
  ent_coef: auto
  target_entropy: auto
  net_arch: [256, 256]
  activation: relu
  total_timesteps: 500000
  normalize_observation: true
  clip_observation: 10.0
  normalize_reward: false
  n_workers: null
  checkpoint_interval: 100000
  checkpoint_keep: 2
  device: cpu
  overlap: true
  precision: auto
  torch_threads: 1
  env_options: {}
env: musclebench/LegsWalk-v0
env_config:
  body: legs
  terrain: flat
  target_forward_velocity: 1.2
  target_lateral_velocity: 0.0
  min_height: 0.8
  min_height_above_feet: 0.61
  max_rotation: 0.8
  hip_period: 100
  hip_amplitude: 0.8
  velocity_kernel: gaussian
  start: stride
  stride_frame: null
  reset_noise_scale: null
  initial_forward_velocity: 0.0
  hill_height: 0.63
  rough_range: [-0.02, 0.06]
  velocity_weight: 5.0
  cyclic_hip_weight: 10.0
  reference_rotation_weight: 10.0
  joint_angle_weight: 5.0
  action_regularization_weight: 0.0
  done_weight: 100.0
  max_episode_steps: 1000
musclebench_version: 0.1.0
git_commit: 5e6ef9b0c93909e698dfaa5448ae3108b87a38cb
git_dirty: false
steps: 500000
seeds: [0]
final_returns: [334.0507377806963]
mean: 334.0507377806963
std: 0.0
curve:
- step: 0
  mean: 180.14620055398402
  std: 0.0
  per_seed: [180.14620055398402]
  metrics:
    forward_velocity: [0.6471856044597618]
    distance: [0.28504097555388686]
    fall_rate: [0.0]
- step: 50000
  mean: -55.211384606964906
  std: 0.0
  per_seed: [-55.211384606964906]
  metrics:
    forward_velocity: [0.10582022051319637]
    distance: [0.10559692291602055]
    fall_rate: [1.0]
- step: 100000
  mean: 101.17391686710268
  std: 0.0
  per_seed: [101.17391686710268]
  metrics:
    forward_velocity: [0.47676279670851046]
    distance: [0.5333504734363308]
    fall_rate: [1.0]
- step: 150000
  mean: -203.65267290622626
  std: 0.0
  per_seed: [-203.65267290622626]
  metrics:
    forward_velocity: [0.5298954306473478]
    distance: [0.36687065873592967]
    fall_rate: [1.0]
- step: 200000
  mean: 484.9554124728944
  std: 0.0
  per_seed: [484.9554124728944]
  metrics:
    forward_velocity: [0.6274002826744896]
    distance: [0.7702734236528472]
    fall_rate: [1.0]
- step: 250000
  mean: 225.28535193517172
  std: 0.0
  per_seed: [225.28535193517172]
  metrics:
    forward_velocity: [0.15362895666798632]
    distance: [0.22163275380361994]
    fall_rate: [1.0]
- step: 300000
  mean: 598.809487378945
  std: 0.0
  per_seed: [598.809487378945]
  metrics:
    forward_velocity: [0.8392395495163836]
    distance: [0.9367772482981216]
    fall_rate: [1.0]
- step: 350000
  mean: 204.9545993439978
  std: 0.0
  per_seed: [204.9545993439978]
  metrics:
    forward_velocity: [0.4901433074706567]
    distance: [0.6803972462185732]
    fall_rate: [1.0]
- step: 400000
  mean: 202.94114641926745
  std: 0.0
  per_seed: [202.94114641926745]
  metrics:
    forward_velocity: [0.17622217783966213]
    distance: [0.3490810919257903]
    fall_rate: [1.0]
- step: 450000
  mean: 470.93644055443144
  std: 0.0
  per_seed: [470.93644055443144]
  metrics:
    forward_velocity: [1.0069624577485838]
    distance: [1.0229321960956845]
    fall_rate: [0.0]
- step: 500000
  mean: 334.0507377806963
  std: 0.0
  per_seed: [334.0507377806963]
  metrics:
    forward_velocity: [0.4004040126439506]
    distance: [0.44523850259753833]
    fall_rate: [1.0]
protocol:
  eval_every: 50000
  eval_episodes: 5
  eval_seeds: [10000, 10001, 10002, 10003, 10004]
  deterministic: true
  n_envs: 80
  backend: local
  trained_steps: [500000]
  precision: bf16
  overlap: true
  sampler_workers: 1
steps_per_second: 186.18738600714488
wall_seconds: 2776.057979921
hardware:
  node: vm
  platform: Linux-6.18.44-fc-v3296-x86_64-with-glibc2.36
  python: 3.11.7
  cpu: AMD EPYC
  logical_cores: 2
  memory_gib: 23.5
  torch: 2.13.0+cpu
  torch_threads: 1
  gpu: null
  cpu_arch: x86_64
  cpu_bf16_native: true
  cpu_bf16_flags: [avx512_bf16]
  torch_cpu_capability: AVX512
date: '2026-12-20T17:30:47+00:00'
assets:
  model: legs
  mujoco_version: 4.0.1
  ms_human_700: {source: musclebench.assets, files: 237, tree_sha256: 720926d340e3c53a4c1ef53834c97123f2dda7702ab860a1e08f5927618d2718,
    verified: false}
  env_model_sha256: 67592336587c3f315b312051e85806f6cfec5d1befc76f77e2e05ad4ec0af50b
  env_config_sha256: 58ddf8c4dfa706ae6b74e1e0f65b53da815bd340a849e67bcb9275720eda6c05
task_metrics:
  forward_velocity:
    mean: 0.4004040126439506
    std: 0.0
    per_seed: [0.4004040126439506]
  distance:
    mean: 0.44523850259753833
    std: 0.0
    per_seed: [0.44523850259753833]
  fall_rate:
    mean: 1.0
    std: 0.0
    per_seed: [1.0]
