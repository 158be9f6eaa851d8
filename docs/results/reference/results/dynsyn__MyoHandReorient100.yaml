schema_version: 2
agent: dynsyn
agent_config_hash: dd34fec551d6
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
  total_timesteps: 1000000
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
  weight_start: 1000000
  weight_rate: 5.0e-08
  weight_scale: 0.1
  weight_log_std: 0.5
  weight_network: shared
  groups: null
  n_groups: null
  groups_seed: null
  generation_steps: null
env: musclebench/MyoHandReorient100-v0
musclebench_version: 0.1.0
git_commit: cd72467f703a7e25ea9396bae3877d1d536d5337
git_dirty: false
steps: 1000000
seeds: [0, 1, 2]
final_returns: [857.9677801010766, 596.529884874087, 687.4592610034866]
mean: 713.9856419928834
std: 108.36721500366421
curve:
- step: 0
  mean: 290.4911945104174
  std: 42.861249673691525
  per_seed: [283.51806996440774, 241.83217465094276, 346.1233389159017]
  metrics:
    success_rate: [0.1, 0.0, 0.1]
    drop_rate: [0.2, 0.5, 0.2]
- step: 50000
  mean: 142.93260269273551
  std: 35.39878136448963
  per_seed: [168.39296242994305, 92.87363842555547, 167.5312072227081]
  metrics:
    success_rate: [0.0, 0.0, 0.0]
    drop_rate: [0.8, 0.8, 0.7]
- step: 100000
  mean: 472.49775258145763
  std: 133.60842678071594
  per_seed: [483.86627140935536, 630.1532774975111, 303.4737088375063]
  metrics:
    success_rate: [0.2, 0.2, 0.2]
    drop_rate: [0.6, 0.5, 0.4]
- step: 150000
  mean: 531.9046322390085
  std: 125.73115014801742
  per_seed: [361.08944797276183, 660.0803526264884, 574.5440961177753]
  metrics:
    success_rate: [0.1, 0.2, 0.2]
    drop_rate: [0.3, 0.5, 0.2]
- step: 200000
  mean: 566.182216610366
  std: 154.85079625559467
  per_seed: [515.1972125625376, 776.1159034959312, 407.2335337726292]
  metrics:
    success_rate: [0.2, 0.3, 0.2]
    drop_rate: [0.3, 0.5, 0.2]
- step: 250000
  mean: 398.9311381990504
  std: 167.26225378100133
  per_seed: [287.73791882996477, 635.3371593770328, 273.7183363901537]
  metrics:
    success_rate: [0.1, 0.2, 0.1]
    drop_rate: [0.3, 0.5, 0.3]
- step: 300000
  mean: 687.0122304213168
  std: 25.0597550623013
  per_seed: [661.714229824992, 678.1671533946653, 721.1553080442927]
  metrics:
    success_rate: [0.3, 0.4, 0.3]
    drop_rate: [0.2, 0.3, 0.4]
- step: 350000
  mean: 635.4722224508777
  std: 127.7705457636131
  per_seed: [487.04965125814016, 798.9360924215932, 620.4309236728996]
  metrics:
    success_rate: [0.3, 0.4, 0.1]
    drop_rate: [0.3, 0.2, 0.3]
- step: 400000
  mean: 633.2959464940521
  std: 111.3247830621887
  per_seed: [630.3262483294906, 498.4605965764281, 771.1009945762374]
  metrics:
    success_rate: [0.3, 0.3, 0.4]
    drop_rate: [0.3, 0.2, 0.5]
- step: 450000
  mean: 626.2062272045183
  std: 31.004680957752377
  per_seed: [600.9486512424112, 607.7950972680451, 669.8749331030989]
  metrics:
    success_rate: [0.3, 0.2, 0.3]
    drop_rate: [0.2, 0.2, 0.3]
- step: 500000
  mean: 692.4026895155399
  std: 59.50957070920366
  per_seed: [659.6437344750487, 641.6463222322689, 775.9180118393022]
  metrics:
    success_rate: [0.3, 0.3, 0.2]
    drop_rate: [0.3, 0.2, 0.5]
- step: 550000
  mean: 712.6179414790191
  std: 91.38856499129155
  per_seed: [696.8652826347192, 609.4010891965634, 831.5874526057753]
  metrics:
    success_rate: [0.3, 0.3, 0.3]
    drop_rate: [0.4, 0.3, 0.5]
- step: 600000
  mean: 693.447002708896
  std: 43.84015550321604
  per_seed: [701.8609061279345, 636.0437774103314, 742.436324588422]
  metrics:
    success_rate: [0.4, 0.3, 0.3]
    drop_rate: [0.5, 0.2, 0.5]
- step: 650000
  mean: 639.2502405641297
  std: 42.433066330880465
  per_seed: [692.2903039082902, 588.4215388811884, 637.0388789029105]
  metrics:
    success_rate: [0.3, 0.3, 0.3]
    drop_rate: [0.3, 0.4, 0.4]
- step: 700000
  mean: 667.4806529927715
  std: 31.868977625219344
  per_seed: [693.5196321669551, 686.3190709796231, 622.6032558317363]
  metrics:
    success_rate: [0.3, 0.2, 0.3]
    drop_rate: [0.4, 0.3, 0.3]
- step: 750000
  mean: 668.7583717961285
  std: 9.753125079622661
  per_seed: [673.3653713815416, 677.7139500892667, 655.1957939175772]
  metrics:
    success_rate: [0.3, 0.3, 0.2]
    drop_rate: [0.4, 0.2, 0.7]
- step: 800000
  mean: 663.585593793798
  std: 70.81685226478788
  per_seed: [751.2027533059742, 661.78849897103, 577.7655291043897]
  metrics:
    success_rate: [0.3, 0.3, 0.5]
    drop_rate: [0.4, 0.5, 0.4]
- step: 850000
  mean: 889.1864537544287
  std: 41.95301139313834
  per_seed: [889.0129903451925, 837.8916695193293, 940.6547013987641]
  metrics:
    success_rate: [0.3, 0.4, 0.4]
    drop_rate: [0.4, 0.4, 0.4]
- step: 900000
  mean: 831.670704713118
  std: 20.412257713397715
  per_seed: [809.5208696299675, 826.7134981976891, 858.7777463116975]
  metrics:
    success_rate: [0.3, 0.3, 0.3]
    drop_rate: [0.5, 0.4, 0.5]
- step: 950000
  mean: 709.8148906137949
  std: 32.9232706868133
  per_seed: [748.6864100737145, 668.183042033914, 712.5752197337563]
  metrics:
    success_rate: [0.3, 0.2, 0.3]
    drop_rate: [0.5, 0.5, 0.6]
- step: 1000000
  mean: 713.9856419928834
  std: 108.36721500366421
  per_seed: [857.9677801010766, 596.529884874087, 687.4592610034866]
  metrics:
    success_rate: [0.3, 0.3, 0.2]
    drop_rate: [0.5, 0.6, 0.5]
protocol:
  eval_every: 50000
  eval_episodes: 10
  eval_seeds: [10000, 10001, 10002, 10003, 10004, 10005, 10006, 10007, 10008, 10009]
  deterministic: true
  n_envs: 80
  backend: local
  trained_steps: [1000000, 1000000, 1000000]
  precision: bf16
  overlap: true
  sampler_workers: 1
steps_per_second: 712.0575218558806
wall_seconds: 4516.012217458998
hardware:
  node: vm
  platform: Linux-6.18.44-fc-v2633-x86_64-with-glibc2.36
  python: 3.11.7
  cpu: Intel(R) Xeon(R) Processor
  logical_cores: 2
  memory_gib: 23.5
  torch: 2.13.0+cpu
  torch_threads: 1
  gpu: null
  cpu_arch: x86_64
  cpu_bf16_native: true
  cpu_bf16_flags: [amx_bf16, avx512_bf16]
  torch_cpu_capability: AVX512
date: '2026-12-16T06:23:48+00:00'
assets:
  model: myohand
  mujoco_version: 4.0.1
  myohand: {source: myo-sim, myo_sim_version: 0.2.3, model_xml_sha256: bbf1fbdeb19ef5f74132c3029c22c6b799e7c41acadccfd5f545646dfc14a075}
  env_model_sha256: c1fe9ae7a3ea94e80fd39128af1052bb5cc2f57586bdf9a2dfe233d8014b679e
task_metrics:
  success_rate:
    mean: 0.26666666666666666
    std: 0.04714045207910316
    per_seed: [0.3, 0.3, 0.2]
  drop_rate:
    mean: 0.5333333333333333
    std: 0.04714045207910316
    per_seed: [0.5, 0.6, 0.5]
notes: 'first reference set: paper configuration, Tables A.3/A.4; the weight bound opens at weight_start
  = 1e6 steps, so up to 1e6 steps DynSyn acts through its group actions only'
