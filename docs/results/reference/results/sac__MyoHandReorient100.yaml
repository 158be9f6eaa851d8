schema_version: 2
agent: sac
agent_config_hash: d11e9a064589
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
env: musclebench/MyoHandReorient100-v0
musclebench_version: 0.1.0
git_commit: 1ef0f5340e6a72e07f3748237a2bce9e64e70922
git_dirty: false
steps: 1000000
seeds: [0, 1, 2]
final_returns: [719.6030041890144, 752.9585497496703, 665.9918431515863]
mean: 712.8511323634237
std: 35.82357551474737
curve:
- step: 0
  mean: 222.44506356099302
  std: 9.115975001637906
  per_seed: [228.65942810490475, 209.55586946465968, 229.11989311341458]
  metrics:
    success_rate: [0.0, 0.0, 0.0]
    drop_rate: [0.2, 0.2, 0.2]
- step: 50000
  mean: 352.67151105197786
  std: 159.62882567530008
  per_seed: [532.5210323384514, 144.58307050039215, 380.91043031708995]
  metrics:
    success_rate: [0.2, 0.0, 0.1]
    drop_rate: [0.7, 0.8, 0.3]
- step: 100000
  mean: 293.8712947137192
  std: 128.9693429224971
  per_seed: [390.8079474119978, 379.2017020788081, 111.60423465035157]
  metrics:
    success_rate: [0.2, 0.2, 0.0]
    drop_rate: [0.4, 0.3, 0.4]
- step: 150000
  mean: 210.22232804714488
  std: 27.280636801464656
  per_seed: [247.56871953442374, 199.9327471920437, 183.16551741496718]
  metrics:
    success_rate: [0.2, 0.1, 0.1]
    drop_rate: [0.4, 0.5, 0.3]
- step: 200000
  mean: 350.3513065317734
  std: 25.95570357479341
  per_seed: [339.9050984777399, 386.04907831846725, 325.0997427991132]
  metrics:
    success_rate: [0.1, 0.1, 0.1]
    drop_rate: [0.5, 0.2, 0.4]
- step: 250000
  mean: 473.4167210125167
  std: 87.46211099568093
  per_seed: [564.2777808656581, 500.6679091552384, 355.30447301665356]
  metrics:
    success_rate: [0.2, 0.1, 0.1]
    drop_rate: [0.3, 0.2, 0.1]
- step: 300000
  mean: 532.5181291886312
  std: 169.928498530341
  per_seed: [772.4795069101328, 401.2482941837617, 423.8265864719991]
  metrics:
    success_rate: [0.3, 0.1, 0.2]
    drop_rate: [0.1, 0.2, 0.2]
- step: 350000
  mean: 367.58800950681416
  std: 83.70716519286088
  per_seed: [477.31022050871036, 351.21211631629626, 274.241691695436]
  metrics:
    success_rate: [0.1, 0.1, 0.3]
    drop_rate: [0.2, 0.5, 0.2]
- step: 400000
  mean: 526.6055625038845
  std: 56.17526581909921
  per_seed: [522.2793833820593, 597.4669334510451, 460.07037067854924]
  metrics:
    success_rate: [0.2, 0.4, 0.2]
    drop_rate: [0.3, 0.1, 0.2]
- step: 450000
  mean: 625.2411979261052
  std: 101.99694938559259
  per_seed: [708.3784652731119, 685.756904920037, 481.5882235851667]
  metrics:
    success_rate: [0.3, 0.3, 0.4]
    drop_rate: [0.2, 0.2, 0.2]
- step: 500000
  mean: 543.5032879537258
  std: 186.7368859221959
  per_seed: [807.2835900812266, 400.61490962272353, 422.6113641572274]
  metrics:
    success_rate: [0.4, 0.2, 0.2]
    drop_rate: [0.3, 0.3, 0.1]
- step: 550000
  mean: 450.1109982123526
  std: 189.82765098116255
  per_seed: [532.0586185028573, 630.5310593961901, 187.7433167380106]
  metrics:
    success_rate: [0.2, 0.2, 0.2]
    drop_rate: [0.4, 0.3, 0.4]
- step: 600000
  mean: 537.983974460575
  std: 167.0812601026621
  per_seed: [683.1721482772198, 626.8349768367551, 303.9447982677503]
  metrics:
    success_rate: [0.3, 0.1, 0.4]
    drop_rate: [0.3, 0.2, 0.3]
- step: 650000
  mean: 634.3390055179233
  std: 64.92641376050629
  per_seed: [626.0974693011158, 717.6571007042719, 559.2624465483822]
  metrics:
    success_rate: [0.2, 0.4, 0.3]
    drop_rate: [0.5, 0.4, 0.2]
- step: 700000
  mean: 620.3769478861964
  std: 155.90223255607862
  per_seed: [780.4340383840386, 409.0298776304104, 671.6669276441404]
  metrics:
    success_rate: [0.4, 0.2, 0.3]
    drop_rate: [0.1, 0.3, 0.1]
- step: 750000
  mean: 614.1659946285146
  std: 81.52054727997827
  per_seed: [601.5705331029143, 719.7079453991247, 521.2195053835046]
  metrics:
    success_rate: [0.3, 0.4, 0.3]
    drop_rate: [0.4, 0.4, 0.3]
- step: 800000
  mean: 666.952203290865
  std: 68.07383989981133
  per_seed: [751.9065286201796, 663.694212901237, 585.2558683511782]
  metrics:
    success_rate: [0.4, 0.3, 0.4]
    drop_rate: [0.5, 0.6, 0.2]
- step: 850000
  mean: 588.0553855409019
  std: 104.12060256301729
  per_seed: [621.0403094399151, 695.8434365999154, 447.28241058287523]
  metrics:
    success_rate: [0.3, 0.2, 0.2]
    drop_rate: [0.4, 0.2, 0.2]
- step: 900000
  mean: 725.2627889238846
  std: 54.008083514643374
  per_seed: [653.8178840756058, 737.596594405494, 784.3738882905542]
  metrics:
    success_rate: [0.3, 0.2, 0.3]
    drop_rate: [0.5, 0.3, 0.2]
- step: 950000
  mean: 730.6330950554742
  std: 75.20536919255832
  per_seed: [784.4964843239303, 783.1232035074867, 624.2795973350055]
  metrics:
    success_rate: [0.3, 0.3, 0.3]
    drop_rate: [0.4, 0.5, 0.3]
- step: 1000000
  mean: 712.8511323634237
  std: 35.82357551474737
  per_seed: [719.6030041890144, 752.9585497496703, 665.9918431515863]
  metrics:
    success_rate: [0.4, 0.3, 0.5]
    drop_rate: [0.3, 0.4, 0.2]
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
steps_per_second: 510.085967574561
wall_seconds: 6466.899827429001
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
date: '2026-12-16T02:42:25+00:00'
assets:
  model: myohand
  mujoco_version: 4.0.1
  myohand: {source: myo-sim, myo_sim_version: 0.2.3, model_xml_sha256: bbf1fbdeb19ef5f74132c3029c22c6b799e7c41acadccfd5f545646dfc14a075}
  env_model_sha256: c1fe9ae7a3ea94e80fd39128af1052bb5cc2f57586bdf9a2dfe233d8014b679e
task_metrics:
  success_rate:
    mean: 0.39999999999999997
    std: 0.08164965809277261
    per_seed: [0.4, 0.3, 0.5]
  drop_rate:
    mean: 0.3
    std: 0.08164965809277261
    per_seed: [0.3, 0.4, 0.2]
notes: 'first reference set: paper configuration, Tables A.3/A.4'
