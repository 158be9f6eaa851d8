schema_version: 3
agent: sac
agent_config_hash: a7a42fc1e7ea
agent_config:
  learning_rate: 0.001
  learning_rate_schedule: linear
  batch_size: 256
  buffer_size: 3000000
  learning_starts: 100
  gamma: 0.99
  tau: 0.005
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
env: musclebench/MyoLegsWalk-v0
env_config:
  body: myolegs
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
  action_regularization_weight: 1.0
  done_weight: 100.0
  max_episode_steps: 1000
musclebench_version: 0.1.0
git_commit: 5e6ef9b0c93909e698dfaa5448ae3108b87a38cb
git_dirty: false
steps: 500000
seeds: [0]
final_returns: [578.007976274539]
mean: 578.007976274539
std: 0.0
curve:
- step: 0
  mean: 164.9637962684447
  std: 0.0
  per_seed: [164.9637962684447]
  metrics:
    forward_velocity: [1.661313257823607]
    distance: [0.39541890675475483]
    fall_rate: [1.0]
- step: 50000
  mean: 60.090353513363745
  std: 0.0
  per_seed: [60.090353513363745]
  metrics:
    forward_velocity: [1.777844677720974]
    distance: [0.3698401290646347]
    fall_rate: [1.0]
- step: 100000
  mean: 199.28716709334213
  std: 0.0
  per_seed: [199.28716709334213]
  metrics:
    forward_velocity: [1.5959012610235144]
    distance: [0.5232442761756073]
    fall_rate: [0.0]
- step: 150000
  mean: 210.92204874682216
  std: 0.0
  per_seed: [210.92204874682216]
  metrics:
    forward_velocity: [1.683534776622786]
    distance: [0.7881470499452468]
    fall_rate: [1.0]
- step: 200000
  mean: 198.73994131153586
  std: 0.0
  per_seed: [198.73994131153586]
  metrics:
    forward_velocity: [1.6584958353069186]
    distance: [0.8739055883049842]
    fall_rate: [1.0]
- step: 250000
  mean: 163.95812154167646
  std: 0.0
  per_seed: [163.95812154167646]
  metrics:
    forward_velocity: [1.4748748930940498]
    distance: [0.9884848071644197]
    fall_rate: [1.0]
- step: 300000
  mean: 274.2215095360564
  std: 0.0
  per_seed: [274.2215095360564]
  metrics:
    forward_velocity: [1.6719056618486732]
    distance: [1.1494657430689526]
    fall_rate: [1.0]
- step: 350000
  mean: 211.02572332916662
  std: 0.0
  per_seed: [211.02572332916662]
  metrics:
    forward_velocity: [1.8357418635065454]
    distance: [0.9678474878313326]
    fall_rate: [1.0]
- step: 400000
  mean: 239.20894896072542
  std: 0.0
  per_seed: [239.20894896072542]
  metrics:
    forward_velocity: [1.4085176985160903]
    distance: [0.9855308622058795]
    fall_rate: [0.0]
- step: 450000
  mean: 221.4218552162744
  std: 0.0
  per_seed: [221.4218552162744]
  metrics:
    forward_velocity: [1.280354344509307]
    distance: [1.1137640344696436]
    fall_rate: [1.0]
- step: 500000
  mean: 578.007976274539
  std: 0.0
  per_seed: [578.007976274539]
  metrics:
    forward_velocity: [1.4341148851747196]
    distance: [1.3170895694665772]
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
steps_per_second: 996.3635172015302
wall_seconds: 518.110123857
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
date: '2026-12-20T18:37:05+00:00'
assets:
  model: myolegs
  mujoco_version: 4.0.1
  myolegs: {source: myo-sim, myo_sim_version: 0.2.3, model_xml_sha256: e4afb1b2ac1608c167bdf95d54da2f1411542c2574f5e0b198afe2c509530878}
  env_model_sha256: 7038deeb0203c0d87e79ea81181cd07de0f35e02622e5b88d5fd753ccd32f193
  env_config_sha256: 23c59203e96c21d866c93e2ea9aa27895297f48935ae2b14cbf3b13dfb5e98bc
task_metrics:
  forward_velocity:
    mean: 1.4341148851747196
    std: 0.0
    per_seed: [1.4341148851747196]
  distance:
    mean: 1.3170895694665772
    std: 0.0
    per_seed: [1.3170895694665772]
  fall_rate:
    mean: 1.0
    std: 0.0
    per_seed: [1.0]
