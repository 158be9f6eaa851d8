schema_version: 2
agent: sar
agent_config_hash: 24afd1f7f8a2
agent_config:
  activation: relu
  batch_size: 256
  blend_weight: 0.66
  buffer_size: 3000000
  checkpoint_interval: 100000
  checkpoint_keep: 2
  clip_observation: 10.0
  collection_episodes: 2000
  device: cpu
  ent_coef: auto
  gamma: 0.98
  gradient_steps: 4
  learning_rate: 0.001
  learning_rate_schedule: linear
  learning_starts: 100
  n_envs: 80
  n_workers: null
  net_arch: [256, 256]
  normalize_observation: true
  normalize_reward: false
  overlap: true
  play_timesteps: 500000
  precision: auto
  preview_episodes: 100
  return_percentile: 80
  synergy_dim: 20
  synergy_path: null
  target_entropy: auto
  target_update_interval: 1
  tau: 0.02
  torch_threads: 1
  total_timesteps: 500000
  train_freq: 1
env: musclebench/MyoHandReorient100-v0
musclebench_version: 0.1.0
git_commit: 1ef0f5340e6a72e07f3748237a2bce9e64e70922
git_dirty: false
steps: 1000000
seeds: [0, 1, 2]
final_returns: [523.0190030086876, 737.3634367060541, 306.09403207760863]
mean: 522.1588239307835
std: 176.06604778354819
curve:
- step: 0
  mean: 222.44506356099302
  std: 9.115975001637906
  per_seed: [228.65942810490475, 209.55586946465968, 229.11989311341458]
  metrics:
    drop_rate: [0.2, 0.2, 0.2]
    success_rate: [0.0, 0.0, 0.0]
- step: 50000
  mean: 171.022649489061
  std: 43.48349012224282
  per_seed: [231.913630674187, 133.13154424415015, 148.02277354884586]
  metrics:
    drop_rate: [0.6, 0.1, 0.3]
    success_rate: [0.0, 0.0, 0.0]
- step: 100000
  mean: 298.9391187607753
  std: 144.06809464559296
  per_seed: [500.23554651892965, 171.02856875524148, 225.55324100815477]
  metrics:
    drop_rate: [0.1, 0.3, 0.3]
    success_rate: [0.2, 0.1, 0.2]
- step: 150000
  mean: 340.31735821500865
  std: 61.17800343522778
  per_seed: [399.78889958304205, 365.0010140436247, 256.16216101835926]
  metrics:
    drop_rate: [0.3, 0.4, 0.5]
    success_rate: [0.2, 0.2, 0.0]
- step: 200000
  mean: 362.576925052141
  std: 168.01518093338868
  per_seed: [225.9138905288716, 599.2416320960874, 262.5752525314641]
  metrics:
    drop_rate: [0.2, 0.1, 0.4]
    success_rate: [0.1, 0.2, 0.3]
- step: 250000
  mean: 318.32186745521193
  std: 34.093085057920554
  per_seed: [355.0316101281186, 327.03734461700725, 272.8966476205098]
  metrics:
    drop_rate: [0.0, 0.3, 0.4]
    success_rate: [0.2, 0.1, 0.1]
- step: 300000
  mean: 263.79845586082746
  std: 75.32898504137118
  per_seed: [325.6006945030196, 157.7505039041849, 308.0441691752779]
  metrics:
    drop_rate: [0.2, 0.5, 0.3]
    success_rate: [0.2, 0.1, 0.1]
- step: 350000
  mean: 438.1386493403649
  std: 196.82673380891458
  per_seed: [620.3495867418667, 164.7956284411786, 529.2707328380495]
  metrics:
    drop_rate: [0.4, 0.5, 0.2]
    success_rate: [0.3, 0.2, 0.3]
- step: 400000
  mean: 299.6265316287009
  std: 160.0507899409945
  per_seed: [523.5941012529067, 159.3005722603928, 215.9849213728031]
  metrics:
    drop_rate: [0.3, 0.4, 0.3]
    success_rate: [0.3, 0.1, 0.2]
- step: 450000
  mean: 400.0719615711905
  std: 147.31693424701373
  per_seed: [602.7566750574194, 256.98515773433166, 340.4740519218205]
  metrics:
    drop_rate: [0.4, 0.3, 0.1]
    success_rate: [0.3, 0.1, 0.1]
- step: 500000
  mean: 103.5247596698793
  std: 16.114646921247843
  per_seed: [110.3979749434407, 118.90548319209097, 81.2708208741062]
  metrics:
    drop_rate: [1.0, 1.0, 1.0]
    success_rate: [0.0, 0.0, 0.0]
- step: 550000
  mean: 293.3130990165132
  std: 64.00968581596696
  per_seed: [383.2649013454313, 257.1329218542406, 239.54147384986783]
  metrics:
    drop_rate: [0.7, 0.4, 0.1]
    success_rate: [0.0, 0.0, 0.0]
- step: 600000
  mean: 218.77965831158954
  std: 65.60343811924668
  per_seed: [175.19619495132167, 311.5014818480145, 169.64129813543246]
  metrics:
    drop_rate: [0.3, 0.3, 0.0]
    success_rate: [0.0, 0.1, 0.1]
- step: 650000
  mean: 333.29618680658893
  std: 153.74905330292484
  per_seed: [487.1547871585308, 389.4225344274121, 123.31123883382391]
  metrics:
    drop_rate: [0.5, 0.2, 0.5]
    success_rate: [0.1, 0.2, 0.0]
- step: 700000
  mean: 355.0676248342388
  std: 154.33288562355867
  per_seed: [523.9088043515533, 390.427882675451, 150.86618747571214]
  metrics:
    drop_rate: [0.2, 0.6, 0.2]
    success_rate: [0.2, 0.1, 0.1]
- step: 750000
  mean: 445.83656412158234
  std: 236.82248311331244
  per_seed: [689.3800933577694, 523.1684026535062, 124.96119635347142]
  metrics:
    drop_rate: [0.4, 0.6, 0.5]
    success_rate: [0.2, 0.3, 0.0]
- step: 800000
  mean: 371.64292124139655
  std: 202.681154605376
  per_seed: [656.2674361314464, 199.98548035930102, 258.6758472334421]
  metrics:
    drop_rate: [0.3, 0.4, 0.2]
    success_rate: [0.2, 0.2, 0.1]
- step: 850000
  mean: 607.4215492164211
  std: 169.6092228790459
  per_seed: [799.0776641986077, 386.68599426860214, 636.5009891820534]
  metrics:
    drop_rate: [0.1, 0.2, 0.3]
    success_rate: [0.4, 0.2, 0.3]
- step: 900000
  mean: 436.37263255786297
  std: 86.95407816330075
  per_seed: [559.0956044486028, 381.7803187607422, 368.2419744642438]
  metrics:
    drop_rate: [0.3, 0.3, 0.4]
    success_rate: [0.3, 0.2, 0.2]
- step: 950000
  mean: 548.809454105862
  std: 83.20859513030466
  per_seed: [507.3240418876529, 664.9184324769794, 474.18588795295335]
  metrics:
    drop_rate: [0.5, 0.2, 0.2]
    success_rate: [0.2, 0.3, 0.3]
- step: 1000000
  mean: 522.1588239307835
  std: 176.06604778354819
  per_seed: [523.0190030086876, 737.3634367060541, 306.09403207760863]
  metrics:
    drop_rate: [0.3, 0.3, 0.5]
    success_rate: [0.2, 0.4, 0.3]
protocol:
  eval_every: 50000
  eval_episodes: 10
  eval_seeds: [10000, 10001, 10002, 10003, 10004, 10005, 10006, 10007, 10008, 10009]
  deterministic: true
  n_envs: 80
  backend: local
  trained_steps: [1000000, 1000000, 1000000]
  play_steps: 500000
  overlap: true
  precision: bf16
  sampler_workers: 1
steps_per_second: 466.3472853230758
wall_seconds: 6634.6254229510005
hardware:
  cpu: Intel(R) Xeon(R) Processor
  cpu_arch: x86_64
  cpu_bf16_flags: [amx_bf16, avx512_bf16]
  cpu_bf16_native: true
  gpu: null
  logical_cores: 2
  memory_gib: 23.5
  node: vm
  platform: Linux-6.18.44-fc-v2633-x86_64-with-glibc2.36
  python: 3.11.7
  torch: 2.13.0+cpu
  torch_cpu_capability: AVX512
  torch_threads: 1
date: '2026-12-16T05:08:13+00:00'
assets:
  model: myohand
  mujoco_version: 4.0.1
  myohand: {source: myo-sim, myo_sim_version: 0.2.3, model_xml_sha256: bbf1fbdeb19ef5f74132c3029c22c6b799e7c41acadccfd5f545646dfc14a075}
  env_model_sha256: c1fe9ae7a3ea94e80fd39128af1052bb5cc2f57586bdf9a2dfe233d8014b679e
task_metrics:
  drop_rate:
    mean: 0.3666666666666667
    std: 0.09428090415820635
    per_seed: [0.3, 0.3, 0.5]
  success_rate:
    mean: 0.30000000000000004
    std: 0.08164965809277261
    per_seed: [0.2, 0.4, 0.3]
notes: 'first reference set: paper configuration, Tables A.3/A.4; play phase = half of the budget
  (Table A.3''s split), protocol.play_steps'
