env: musclebench/MyoLegsWalk-v0
entries:
- schema_version: 1
  agent: sac
  agent_config_hash: d1b72b2b9862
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
    n_envs: 4
    ent_coef: auto
    target_entropy: auto
    net_arch: [256, 256]
    activation: relu
    total_timesteps: 2000
    normalize_observation: true
    clip_observation: 10.0
    normalize_reward: false
    n_workers: null
    checkpoint_interval: 100000
    checkpoint_keep: 2
    device: cpu
    torch_threads: 1
  env: musclebench/MyoLegsWalk-v0
  musclebench_version: 0.1.0
  git_commit: d4b429dfc77db9aeb7291893aa27e89bfed31611
  git_dirty: false
  steps: 2000
  seeds: [0, 1]
  final_returns: [-140.66041057207315, -90.57665615558497]
  mean: -115.61853336382906
  std: 25.041877208244088
  curve:
  - {step: 0, mean: 81.26881170858441, std: 2.312951883779803}
  - {step: 1000, mean: -135.9667634399194, std: 96.69842782013652}
  - {step: 2000, mean: -115.61853336382906, std: 25.041877208244088}
  protocol:
    eval_every: 1000
    eval_episodes: 2
    eval_seeds: [10000, 10001]
    deterministic: true
    n_envs: 4
    backend: local
    trained_steps: [2000, 2000]
  steps_per_second: 36.69798772554655
  wall_seconds: 123.25227108099989
  hardware: {node: vm, platform: Linux-6.18.44-fc-v1607-x86_64-with-glibc2.36, python: 3.11.7, cpu: AMD
      EPYC, logical_cores: 2, memory_gib: 23.5, torch: 2.13.0+cpu, torch_threads: 1, gpu: null}
  date: '2026-12-13T15:11:55+00:00'
  assets:
    model: myolegs
    mujoco_version: 4.0.1
    myolegs: {source: myo-sim, myo_sim_version: 0.2.3, model_xml_sha256: 5c3663c86568fb0d7e8e11778a56f8e44664dca40bc0e1cdd1ee8e34b2c5316a}
    env_model_sha256: 81583c3f80d71c1a5158bf69f12150a028561d3872877d581aeaa10ab67da04a
- schema_version: 1
  agent: dynsyn
  agent_config_hash: 33f828199610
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
    n_envs: 4
    ent_coef: auto
    target_entropy: auto
    net_arch: [256, 256]
    activation: relu
    total_timesteps: 2000
    normalize_observation: true
    clip_observation: 10.0
    normalize_reward: false
    n_workers: null
    checkpoint_interval: 100000
    checkpoint_keep: 2
    device: cpu
    torch_threads: 1
    weight_start: 1000000
    weight_rate: 5.0e-08
    weight_scale: 0.1
    weight_log_std: 0.5
    groups: null
  env: musclebench/MyoLegsWalk-v0
  musclebench_version: 0.1.0
  git_commit: d4b429dfc77db9aeb7291893aa27e89bfed31611
  git_dirty: false
  steps: 2000
  seeds: [0, 1]
  final_returns: [-256.5923926252656, -39.06822422012789]
  mean: -147.83030842269673
  std: 108.76208420256884
  curve:
  - {step: 0, mean: 68.13558865075547, std: 19.525561439703523}
  - {step: 1000, mean: -114.13960508928704, std: 45.745406838863886}
  - {step: 2000, mean: -147.83030842269673, std: 108.76208420256884}
  protocol:
    eval_every: 1000
    eval_episodes: 2
    eval_seeds: [10000, 10001]
    deterministic: true
    n_envs: 4
    backend: local
    trained_steps: [2000, 2000]
  steps_per_second: 35.506144208315774
  wall_seconds: 125.68456446300024
  hardware: {node: vm, platform: Linux-6.18.44-fc-v1607-x86_64-with-glibc2.36, python: 3.11.7, cpu: AMD
      EPYC, logical_cores: 2, memory_gib: 23.5, torch: 2.13.0+cpu, torch_threads: 1, gpu: null}
  date: '2026-12-13T15:14:05+00:00'
  assets:
    model: myolegs
    mujoco_version: 4.0.1
    myolegs: {source: myo-sim, myo_sim_version: 0.2.3, model_xml_sha256: 5c3663c86568fb0d7e8e11778a56f8e44664dca40bc0e1cdd1ee8e34b2c5316a}
    env_model_sha256: 81583c3f80d71c1a5158bf69f12150a028561d3872877d581aeaa10ab67da04a
- schema_version: 1
  agent: sar
  agent_config_hash: e6442b3444c5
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
    n_envs: 4
    ent_coef: auto
    target_entropy: auto
    net_arch: [256, 256]
    activation: relu
    total_timesteps: 2000
    normalize_observation: true
    clip_observation: 10.0
    normalize_reward: false
    n_workers: null
    checkpoint_interval: 100000
    checkpoint_keep: 2
    device: cpu
    torch_threads: 1
    play_timesteps: 1500000
    synergy_dim: 20
    blend_weight: 0.66
    preview_episodes: 100
    return_percentile: 80
    collection_episodes: 2000
    synergy_path: null
  env: musclebench/MyoLegsWalk-v0
  musclebench_version: 0.1.0
  git_commit: d4b429dfc77db9aeb7291893aa27e89bfed31611
  git_dirty: false
  steps: 2000
  seeds: [0, 1]
  final_returns: [-182.63231389460844, -111.67672350758797]
  mean: -147.1545187010982
  std: 35.47779519351024
  curve:
  - {step: 0, mean: 81.26881170858441, std: 2.312951883779803}
  - {step: 1000, mean: -71.00337255101007, std: 12.87602594407262}
  - {step: 2000, mean: -147.1545187010982, std: 35.47779519351024}
  protocol:
    eval_every: 1000
    eval_episodes: 2
    eval_seeds: [10000, 10001]
    deterministic: true
    n_envs: 4
    backend: local
    trained_steps: [2000, 2000]
  steps_per_second: 36.09300190703267
  wall_seconds: 124.2880518969996
  hardware: {node: vm, platform: Linux-6.18.44-fc-v1607-x86_64-with-glibc2.36, python: 3.11.7, cpu: AMD
      EPYC, logical_cores: 2, memory_gib: 23.5, torch: 2.13.0+cpu, torch_threads: 1, gpu: null}
  date: '2026-12-13T15:16:14+00:00'
  assets:
    model: myolegs
    mujoco_version: 4.0.1
    myolegs: {source: myo-sim, myo_sim_version: 0.2.3, model_xml_sha256: 5c3663c86568fb0d7e8e11778a56f8e44664dca40bc0e1cdd1ee8e34b2c5316a}
    env_model_sha256: 81583c3f80d71c1a5158bf69f12150a028561d3872877d581aeaa10ab67da04a
