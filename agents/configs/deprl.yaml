# DEP-RL (Schumacher et al., ICLR 2023) as the paper's exploration baseline: SAC (sac.yaml, Table
# A.3's SAC rows, which the paper applies to every algorithm it does not list otherwise) whose
# training envs the DEP controller drives during interventions (docs/agents.md, "DEP-RL";
# docs/decisions.md for the readings of the table). Every value below is the paper's Table A.3
# ("DEP-RL", standard tasks) unless its comment says otherwise; Table A.4 (generalization tasks)
# lists the same values as Table A.3's standard column, so those tasks use their standard task's
# entry (which holds only the prefill's length, not a table value).
default:
  # --- the DEP controller (agents/deprl/dep.py)
  dep_bias_rate: 0.002           # "Bias rate"
  dep_buffer_size: 200           # "Buffer size of DEP": sensor history; must hold dep_tau + dep_time_dist
  dep_kappa: 1169.7              # "Kappa": norm of each normalized controller row and gain of tanh
  # "Normalization: Independent": as the deprl package (0.3.2) computes it, column k of C scaled
  # by kappa / |row k of R = C M^T|; independent_rows (each row to norm kappa) is the other
  # reading, kept as an option (docs/decisions.md).
  dep_normalization: independent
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
  # Not in the table: the prefill (docs/agents.md, "DEP-RL"). DEP drives every env while fewer
  # than dep_warmup_steps environment steps (summed over the envs) have been taken, C learning
  # all the while, and the replay stores DEP's actions; SAC's first update comes after it
  # (learning_starts raised to it). Upstream's steps_before_batches, counted the same way (its
  # trainer adds the number of workers per step). 0: no prefill (SB3's uniform warm-up for
  # learning_starts). Sources, martius-lab/depRL at 790df86 (the deprl 0.3.2 controller):
  # default: Tonic's Buffer default, steps_before_batches=int(1e4)
  # (deprl/vendor/tonic/replays/buffers.py), for tasks of no family upstream configured.
  dep_warmup_steps: 10000
  # --- the SAC underneath
  n_step: 2                      # "Return steps 2": 2-step returns (agents/deprl/replay.py)
  ent_coef: 0.2                  # "Entropy coeff. 0.2": fixed (sac.yaml: auto)
  learning_rate: 3.0e-4          # "Learning rate 3e-4"
  learning_rate_schedule: constant  # the table gives a number, not linear_schedule as for SAC
  n_envs: 80                     # "Environment number (parallel * sequential) 80*1" (= sac.yaml)
  # Training steps: not in the DEP-RL rows; the paper trains every method but SAR for the same
  # steps (Section 5), so total_timesteps is sac.yaml's (3e6; FullBody-Gait 5e7, Ostrich-Run 5e6).
envs:
  # The prefill per task family (upstream's experiment configs; Table A.4 tasks use their
  # standard task's entry):
  MyoLegsWalk:
    dep_warmup_steps: 200000     # experiments/myosuite_training_files/myoLegWalk.yaml: steps_before_batches=2e5
  LegsWalk:
    # no upstream config for this model; leg walking as MyoLegs: myoLegWalk.yaml 2e5 (the
    # hyfydy walk configs experiments/hyfydy/scone_walk_h*.yaml also give 2e5)
    dep_warmup_steps: 200000
  FullBodyGait:
    dep_warmup_steps: 200000     # walking, as LegsWalk: myoLegWalk.yaml and scone_walk_h*.yaml, 2e5
  MyoHandReorient100:
    dep_warmup_steps: 200000     # MyoHand: experiments/myosuite_training_files/myoRelocate.yaml, 2e5
  ArmLocate:
    dep_warmup_steps: 300000     # arm reaching: experiments/deprl_paper/humanreacher_pointing.json, 3e5
  OstrichRun:                    # Table A.3, Ostrich-Run column
    dep_warmup_steps: 300000     # experiments/deprl_paper/ostrich_dep_running.json: steps_before_batches=3e5
    dep_bias_rate: 0.03
    dep_buffer_size: 90
    intervention_length: 4
    dep_kappa: 20
    dep_s4avg: 1
    dep_tau: 8
