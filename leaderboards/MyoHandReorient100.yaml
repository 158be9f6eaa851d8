env: musclebench/MyoHandReorient100-v0
entries:
- schema_version: 2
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
- schema_version: 2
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
  notes: 'first reference set: paper configuration, Tables A.3/A.4; play phase = half of the budget (Table
    A.3''s split), protocol.play_steps'
- schema_version: 2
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
- schema_version: 3
  agent: deprl
  agent_config_hash: 1a263339ce73
  agent_config:
    activation: relu
    batch_size: 256
    buffer_size: 3000000
    checkpoint_interval: 100000
    checkpoint_keep: 2
    clip_observation: 10.0
    dep_bias_rate: 0.002
    dep_buffer_size: 200
    dep_kappa: 1169.7
    dep_normalization: independent
    dep_q_norm: l2
    dep_regularization: 32
    dep_s4avg: 2
    dep_sensor_delay: 1
    dep_sensors: muscle_length
    dep_tau: 40
    dep_time_dist: 5
    dep_warmup_steps: 200000
    dep_with_learning: true
    device: cpu
    ent_coef: 0.2
    env_options: {}
    gamma: 0.98
    gradient_steps: 4
    intervention_length: 5
    intervention_proba: 0.0004
    learning_rate: 0.0003
    learning_rate_schedule: constant
    learning_starts: 100
    n_envs: 80
    n_step: 2
    n_workers: null
    net_arch: [256, 256]
    normalize_observation: true
    normalize_reward: false
    overlap: true
    precision: auto
    target_entropy: auto
    target_update_interval: 1
    tau: 0.02
    test_episode_every: 3
    torch_threads: 1
    total_timesteps: 1000000
    train_freq: 1
  env: musclebench/MyoHandReorient100-v0
  env_config:
    action_regularization_weight: 5.0
    bonus_cosine_thresholds: [0.9, 0.95]
    bonus_high_factor: 5.0
    bonus_position_threshold: 0.075
    bonus_weight: 10.0
    drop_threshold: 0.075
    drop_weight: 5.0
    max_episode_steps: 50
    muscle_force_scale: 0.001
    orientation_weight: 1.0
    position_weight: 1.0
    target_euler_high: [1.0, 1.2, 0.0]
    target_euler_low: [-1.0, -0.8, 0.0]
  musclebench_version: 0.1.0
  git_commit: d1e8f08ac3f4b57b0e3dd3c0fc630119ee73a3cd
  git_dirty: false
  steps: 1000000
  seeds: [0, 1, 2]
  final_returns: [283.50238006343614, 622.968769000341, 524.322702509212]
  mean: 476.9312838576631
  std: 142.58054384760982
  curve:
  - step: 0
    mean: 222.44359940730283
    std: 9.115735932053697
    per_seed: [228.6585626491436, 209.55472543655165, 229.11751013621324]
    metrics:
      drop_rate: [0.2, 0.2, 0.2]
      success_rate: [0.0, 0.0, 0.0]
  - step: 50000
    mean: 192.32211418679324
    std: 10.232630869581774
    per_seed: [205.84321530653793, 190.02754281987586, 181.095584433966]
    metrics:
      drop_rate: [0.6, 0.6, 0.7]
      success_rate: [0.0, 0.0, 0.0]
  - step: 100000
    mean: 192.27916463116776
    std: 10.302944406188315
    per_seed: [206.35998468187668, 188.48280688347108, 181.9947023281556]
    metrics:
      drop_rate: [0.5, 0.7, 0.7]
      success_rate: [0.0, 0.0, 0.0]
  - step: 150000
    mean: 191.7968542807046
    std: 10.7957670899039
    per_seed: [206.36546897382578, 188.46722518043765, 180.55786868785034]
    metrics:
      drop_rate: [0.5, 0.7, 0.8]
      success_rate: [0.0, 0.0, 0.0]
  - step: 200000
    mean: 192.1179807938379
    std: 10.694656636904496
    per_seed: [206.33026763752144, 189.49198222195054, 180.53169252204174]
    metrics:
      drop_rate: [0.5, 0.7, 0.8]
      success_rate: [0.0, 0.0, 0.0]
  - step: 250000
    mean: 344.95711138999724
    std: 173.02809566698693
    per_seed: [161.88571320113024, 295.8808258988487, 577.1047950700128]
    metrics:
      drop_rate: [0.3, 0.2, 0.2]
      success_rate: [0.0, 0.1, 0.2]
  - step: 300000
    mean: 333.55030554708304
    std: 85.52805198265172
    per_seed: [439.47942361098285, 331.1509319056175, 230.02056112464888]
    metrics:
      drop_rate: [0.2, 0.1, 0.1]
      success_rate: [0.2, 0.1, 0.1]
  - step: 350000
    mean: 431.1531658085407
    std: 25.471336522839675
    per_seed: [435.9477591575818, 459.6741870435155, 397.8375512245249]
    metrics:
      drop_rate: [0.2, 0.2, 0.2]
      success_rate: [0.3, 0.2, 0.0]
  - step: 400000
    mean: 391.2038825733667
    std: 160.645959544668
    per_seed: [505.72407493397077, 503.86885997936133, 164.018712806768]
    metrics:
      drop_rate: [0.2, 0.1, 0.3]
      success_rate: [0.2, 0.3, 0.1]
  - step: 450000
    mean: 488.106310487268
    std: 77.97378938699136
    per_seed: [528.984233203194, 556.3612853531158, 378.97341290549423]
    metrics:
      drop_rate: [0.1, 0.2, 0.3]
      success_rate: [0.2, 0.3, 0.2]
  - step: 500000
    mean: 559.0912437766991
    std: 86.36933608409637
    per_seed: [449.76922885874535, 566.5715760166797, 660.9329264546723]
    metrics:
      drop_rate: [0.2, 0.2, 0.3]
      success_rate: [0.2, 0.3, 0.2]
  - step: 550000
    mean: 435.87806821333606
    std: 25.59785351375648
    per_seed: [471.83398591481966, 414.2594853157164, 421.54073340947207]
    metrics:
      drop_rate: [0.2, 0.2, 0.3]
      success_rate: [0.3, 0.2, 0.2]
  - step: 600000
    mean: 605.5467167560514
    std: 83.71536422075302
    per_seed: [491.4131359398566, 689.8630504167401, 635.3639639115578]
    metrics:
      drop_rate: [0.2, 0.1, 0.2]
      success_rate: [0.1, 0.2, 0.2]
  - step: 650000
    mean: 526.2498267550396
    std: 57.3063351376979
    per_seed: [594.2951497406132, 530.3506433986057, 454.10368712590025]
    metrics:
      drop_rate: [0.2, 0.3, 0.4]
      success_rate: [0.2, 0.2, 0.2]
  - step: 700000
    mean: 536.681247768393
    std: 67.6437547396813
    per_seed: [468.80927224043916, 512.2343396092241, 629.0001314555155]
    metrics:
      drop_rate: [0.1, 0.1, 0.3]
      success_rate: [0.2, 0.3, 0.2]
  - step: 750000
    mean: 408.94638044516023
    std: 94.53131665398578
    per_seed: [325.9343833407998, 541.2048500108806, 359.6999079838004]
    metrics:
      drop_rate: [0.1, 0.1, 0.1]
      success_rate: [0.1, 0.3, 0.1]
  - step: 800000
    mean: 625.4986913086819
    std: 77.43538916163729
    per_seed: [675.4988628166657, 516.1223862817192, 684.8748248276612]
    metrics:
      drop_rate: [0.2, 0.2, 0.1]
      success_rate: [0.3, 0.3, 0.3]
  - step: 850000
    mean: 647.3138782979246
    std: 104.883460562179
    per_seed: [631.2958990713735, 783.0271305862203, 527.6186052361799]
    metrics:
      drop_rate: [0.0, 0.1, 0.1]
      success_rate: [0.2, 0.3, 0.1]
  - step: 900000
    mean: 704.8168961310299
    std: 64.17690842916052
    per_seed: [790.6309098825429, 636.3173191190281, 687.502459391519]
    metrics:
      drop_rate: [0.1, 0.1, 0.2]
      success_rate: [0.3, 0.3, 0.3]
  - step: 950000
    mean: 529.0033824900676
    std: 132.97597575439264
    per_seed: [411.2251955342452, 460.9273658006624, 714.8575861352949]
    metrics:
      drop_rate: [0.2, 0.1, 0.2]
      success_rate: [0.3, 0.3, 0.2]
  - step: 1000000
    mean: 476.9312838576631
    std: 142.58054384760982
    per_seed: [283.50238006343614, 622.968769000341, 524.322702509212]
    metrics:
      drop_rate: [0.2, 0.1, 0.3]
      success_rate: [0.1, 0.1, 0.2]
  protocol:
    eval_every: 50000
    eval_episodes: 10
    eval_seeds: [10000, 10001, 10002, 10003, 10004, 10005, 10006, 10007, 10008, 10009]
    deterministic: true
    n_envs: 80
    backend: local
    trained_steps: [1000000, 1000000, 1000000]
    overlap: true
    precision: fp32
    sampler_workers: 2
    resumed_at:
    - []
    - []
    - [150000]
    resumed_exactly:
    - []
    - []
    - [true]
  steps_per_second: 862.5745924176566
  wall_seconds: 3647.439531139001
  hardware:
    cpu: AMD EPYC
    cpu_arch: x86_64
    cpu_bf16_flags: []
    cpu_bf16_native: false
    gpu: null
    logical_cores: 2
    memory_gib: 23.5
    node: vm
    platform: Linux-6.18.44-fc-v5701-x86_64-with-glibc2.36
    python: 3.11.7
    torch: 2.13.0+cpu
    torch_cpu_capability: AVX2
    torch_threads: 1
  date: '2026-12-24T10:41:33+00:00'
  assets:
    model: myohand
    mujoco_version: 4.0.1
    myohand: {source: myo-sim, myo_sim_version: 0.2.3, model_xml_sha256: bbf1fbdeb19ef5f74132c3029c22c6b799e7c41acadccfd5f545646dfc14a075}
    env_model_sha256: 4f9df9278dfeb06adc880a1b664443800f4fc593d6cd43c5ea34b29a1824d03d
    env_config_sha256: e2b431dc418d8048c32c955d18a4653dff9c564d88e1ff9ebeaf4b6ad709f9d4
  task_metrics:
    drop_rate:
      mean: 0.20000000000000004
      std: 0.0816496580927726
      per_seed: [0.2, 0.1, 0.3]
    success_rate:
      mean: 0.13333333333333333
      std: 0.047140452079103175
      per_seed: [0.1, 0.1, 0.2]
  notes: 'reference set at the paper''s budgets: paper configuration, Tables A.3/A.4'
