# DEP-RL (Schumacher et al., ICLR 2023) as the paper's exploration baseline: SAC (sac.yaml, Table
# A.3's SAC rows, which the paper applies to every algorithm it does not list otherwise) whose
# training envs the DEP controller drives during interventions (docs/agents.md, "DEP-RL";
# docs/decisions.md for the readings of the table). Every value below is the paper's Table A.3
# ("DEP-RL", standard tasks) unless its comment says otherwise; Table A.4 (generalization tasks)
# lists the same values as Table A.3's standard column, so those tasks use `default` (their
# standard task's entry is empty).
default:
  # --- the DEP controller (agents/deprl/dep.py)
  dep_bias_rate: 0.002           # "Bias rate"
  dep_buffer_size: 200           # "Buffer size of DEP": sensor history; must hold dep_tau + dep_time_dist
  dep_kappa: 1169.7              # "Kappa": norm of each normalized controller row and gain of tanh
  dep_normalization: independent # "Normalization: Independent" (each motor's row separately)
  dep_q_norm: l2                 # "Q norm selector: l2" (C x divided by its L2 norm)
  dep_regularization: 32         # "regularization": reg = 10^-32 in both normalizations
  dep_s4avg: 2                   # "s4avg": sensor smoothing, x_s += (x - x_s) / s4avg
  dep_sensor_delay: 1            # "Sensor delay": the action reads the sensors of sensor_delay - 1 steps ago (1: now)
  dep_tau: 40                    # "tau": steps of velocity correlations summed into C
  dep_time_dist: 5               # "Time dist": lag between the correlated velocities
  dep_with_learning: true        # "With learning True": C is learned (false: C stays 0)
  # Sensors: the observation block of the muscle-tendon lengths (env.unwrapped.observation_layout),
  # or a list of observation indices, one per muscle (for envs without a layout). Not in the
  # table: DEP-RL reads muscle lengths (its "+ alpha * force" term is not listed, so alpha = 0).
  dep_sensors: muscle_length
  # --- switching between DEP and the policy (agents/deprl/dep.py: InterventionSchedule)
  intervention_proba: 0.0004     # "Intervention proba": per env and control step, to start an intervention
  # "Intervention length": control steps (upstream: steps of its agent, one per env step). Counted
  # per env here, the step that starts it included.
  intervention_length: 5
  # "Test episode every 3". Upstream's trainer does not test with it: every 3rd training episode
  # is "greedy" (the policy acts, DEP starts no intervention). Here: episodes 0, 3, 6... of each
  # env (0 turns it off). The harness's evaluation episodes never use DEP at all.
  test_episode_every: 3
  # Not in the table: upstream drives the envs with DEP until its first batch; here while
  # num_timesteps < learning_starts (SAC's 100 warm-up steps, instead of uniform random actions).
  dep_warmup: true
  # --- the SAC underneath
  n_step: 2                      # "Return steps 2": 2-step returns (agents/deprl/replay.py)
  ent_coef: 0.2                  # "Entropy coeff. 0.2": fixed (sac.yaml: auto)
  learning_rate: 3.0e-4          # "Learning rate 3e-4"
  learning_rate_schedule: constant  # the table gives a number, not linear_schedule as for SAC
  n_envs: 80                     # "Environment number (parallel * sequential) 80*1" (= sac.yaml)
  # Training steps: not in the DEP-RL rows; the paper trains every method but SAR for the same
  # steps (Section 5), so total_timesteps is sac.yaml's (3e6; FullBody-Gait 5e7, Ostrich-Run 5e6).
envs:
  OstrichRun:                    # Table A.3, Ostrich-Run column
    dep_bias_rate: 0.03
    dep_buffer_size: 90
    intervention_length: 4
    dep_kappa: 20
    dep_s4avg: 1
    dep_tau: 8
