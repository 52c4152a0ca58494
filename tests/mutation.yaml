# The modules scripts/mutation.sh mutates, each with its fast tests (paths inside its package, src/<package>/)
# and the surviving mutants judged equivalent (mutmut's name of the mutant, without its module: the reason).
# docs/reliability.md has the scores.
modules:
  sumo_bridge/v2v.py:
    tests: [test/test_v2v.py]
    equivalent:
      x_loss_draw__mutmut_11: int.from_bytes without a byte order is big-endian since Python 3.11
      xǁV2VChannelǁsubmit__mutmut_21: with loss 0 no draw (always >= 0) is below it, so loss >= 0 drops nothing more
      xǁV2VChannelǁsubmit__mutmut_33: a draw exactly equal to the loss rate (<= instead of <) has probability 0
  rampgame_cav/strategy/players.py:
    tests: [test/test_player_memory.py, test/test_strategy_equations.py, test/test_strategy_scenarios.py]
    equivalent:
      xǁPlayerRegistryǁkind__mutmut_10: the legacy verdict not cached is found again from the first invitation, which never changes
  rampgame_cav/strategy/conflict.py:
    tests: [test/test_conflicts_and_gaps.py, test/test_strategy_equations.py, test/test_strategy_scenarios.py]
    equivalent:
      x_find_conflicts__mutmut_42: sorting a list of one (>= 1 instead of > 1) leaves it as it is
  rampgame_cav/strategy/lanes.py:
    tests: [test/test_conflicts_and_gaps.py, test/test_strategy_equations.py, test/test_strategy_scenarios.py]
    equivalent:
      x_leader_ahead_of__mutmut_9: a track at exactly the competitor's distance in its lane (>= instead of >) would be a second vehicle at the same place
      x_leader_ahead_of__mutmut_13: two tracks at the same distance in one lane (<= instead of <) cannot exist
      x_neighbours__mutmut_8: two leaders at the same distance in one lane (<= instead of <) cannot exist
      x_neighbours__mutmut_12: two followers at the same distance in one lane (>= instead of >) cannot exist
  rampgame_cav/strategy/consensus.py:
    tests: [test/test_strategy_equations.py, test/test_strategy_properties.py, test/test_strategy_scenarios.py]
    equivalent: {}
  rampgame_cav/strategy/costs.py:
    tests: [test/test_strategy_equations.py, test/test_eco_term.py, test/test_strategy_properties.py,
            test/test_strategy_scenarios.py]
    unreached:
      passenger_car: "@lru_cache: loads the shipped MOVES table once, no arithmetic of its own (test_eco_term.py reads it)"
    equivalent:
      x_predicted__mutmut_2: a = 0 stops nothing either way (speeds are never negative, so speed + 0 < 0 is false)
      x_predicted__mutmut_3: for 0 <= a < 1 the speed after the horizon cannot be negative (speeds are never negative)
      x_predicted__mutmut_6: stopping exactly at the horizon's end, both branches give s - a h^2 / 2 and speed 0
      x_predicted_fuel__mutmut_33: a stopped sample idles (MOVES mode 1) at any acceleration above braking's -2 mph/s
      x_risk_1__mutmut_15: at equal speeds the TTC is infinite, its term 0, so (0 + headway) / 2 is headway / 2
  rampgame_cav/strategy/game.py:
    tests: [test/test_strategy_equations.py, test/test_strategy_properties.py, test/test_strategy_scenarios.py]
    equivalent:
      x_solve_cooperative__mutmut_14: under ego_leads != ego_follows, < and <= agree
      x_solve_cooperative__mutmut_18: under ego_s != competitor_s, > and >= agree
      x_solve_cooperative__mutmut_21: a CAV never plays a game against itself (equal ids)
  sumo_bridge/metrics.py:
    tests: [test/test_metrics_collector.py]
    unreached:
      observe_vehicles: "@njit kernel: not mutated yet (hand values in test_metrics_collector.py; tests/test_compiled_kernels.py checks it against its interpreted source bit for bit)"
      step_ttc: "@njit kernel: not mutated yet (hand values in test_metrics_collector.py; tests/test_compiled_kernels.py checks it against its interpreted source bit for bit)"
      MetricsCollector.origin: "@property: a view by vehicle id of the kernel's arrays"
      MetricsCollector.stops: "@property: a view by vehicle id of the kernel's arrays"
      MetricsCollector.merge_s: "@property: a view by vehicle id of the kernel's arrays"
      MetricsCollector.max_zone_end_wait_steps: "@property: a view by vehicle id of the kernel's arrays"
      MetricsCollector.cav_max_zone_end_wait_steps: "@property: a view by vehicle id of the kernel's arrays"
      MetricsCollector.positions: "@property: a view by vehicle id of the kernel's arrays"
      MetricsCollector.traces: "@property: a view by vehicle id of the kernel's arrays"
    equivalent:
      xǁMetricsCollectorǁresult__mutmut_50: with no merge the empty array's sum is 0 anyway (the guard only spares a test)
      xǁMetricsCollectorǁresult__mutmut_60: with no merge numpy's mean of an empty array is NaN anyway (the guard spares a warning)
      xǁMetricsCollectorǁwrite_trajectories__mutmut_16: rows of floats and ints become a float array without dtype=float too
      xǁMetricsCollectorǁwrite_trajectories__mutmut_18: rows of floats and ints become a float array without dtype=float too
      xǁMetricsCollectorǁwrite_trajectories__mutmut_20: numpy infers the row count for reshape(-2, 5) as for reshape(-1, 5)
  rampgame_fuel/movestar.py:
    tests: [test/test_movestar.py]
    equivalent:
      xǁFuelModelǁload__mutmut_11: the shipped CSV files have no quoted line breaks, so newline="" changes nothing
      xǁFuelModelǁload__mutmut_22: the shipped CSV files have no quoted line breaks, so newline="" changes nothing
  sumo_bridge/lockstep.py:
    tests: [test/test_bridge_lockstep.py]
    equivalent:
      xǁLockstepSessionǁ__init____mutmut_7: the bridge begins its first step (begin_step) before it ever asks complete(); nothing reads the value before
      xǁLockstepSessionǁ__init____mutmut_9: the bridge begins its first step (begin_step sets the deadline) before it ever asks timed_out()
      xǁLockstepSessionǁ__init____mutmut_10: the bridge begins its first step (begin_step sets the deadline) before it ever asks timed_out()
  rampgame_cav/lockstep.py:
    tests: [test/test_host_lockstep.py]
    equivalent: {}
  sumo_bridge/radar.py:
    tests: [test/test_radar.py]
    unreached:
      true_targets: "@njit kernel: not mutated yet (hand values in test_radar.py; tests/test_compiled_kernels.py checks it against its interpreted source bit for bit)"
      detected_returns: "@njit kernel: not mutated yet (hand values in test_radar.py; tests/test_compiled_kernels.py checks it against its interpreted source bit for bit)"
    equivalent:
      xǁRadarǁscan__mutmut_4: the CAV indices come as integers; numpy keeps their integer type without dtype
      xǁRadarǁscan__mutmut_6: the CAV indices come as integers; numpy keeps their integer type without dtype
      xǁRadarǁscan__mutmut_24: a larger stride (5 instead of 4 times) keeps the lanes apart as well
      xǁRadarǁscan__mutmut_29: a larger stride (+ 2 instead of + 1 m) keeps the lanes apart as well
      xǁRadarǁscan__mutmut_33: astype(None) is float64, the type asked for
      xǁRadarǁscan__mutmut_36: two vehicles of one lane at the same position cannot exist, so a sort that is not stable orders the same
      xǁRadarǁscan__mutmut_38: two vehicles of one lane at the same position cannot exist, so a sort that is not stable orders the same
      xǁRadarǁscan__mutmut_40: numpy reads the sort kind without regard to case
      xǁRadarǁscan__mutmut_71: searchsorted's default side is "left"
      xǁRadarǁscan__mutmut_124: a float mask of zeros and ones has the same nonzero entries as the boolean one
      xǁRadarǁscan__mutmut_126: a float mask of zeros and ones has the same nonzero entries as the boolean one
      xǁRadarǁscan__mutmut_137: numpy infers a reshape's one negative dimension whatever its value
      xǁRadarǁscan__mutmut_144: numpy infers a reshape's one negative dimension whatever its value
      xǁRadarǁscan__mutmut_161: a uniform draw exactly equal to the detection probability has probability 0
  rampgame_wire/cdr.py:
    tests: [test/test_cdr.py]
    equivalent:
      xǁCodecǁ_get_string__mutmut_24: a cache only saves work; missed, the codec computes the same bytes or strings again
      xǁCodecǁ_get_string__mutmut_25: a cache only saves work; missed, the codec computes the same bytes or strings again
      xǁCodecǁ_get_string_block__mutmut_1: a cache only saves work; missed, the codec computes the same bytes or strings again
      xǁCodecǁ_get_string_block__mutmut_2: a cache only saves work; missed, the codec computes the same bytes or strings again
      xǁCodecǁ_get_string_block__mutmut_5: a cache only saves work; missed, the codec computes the same bytes or strings again
      xǁCodecǁ_get_string_block__mutmut_7: a cache only saves work; missed, the codec computes the same bytes or strings again
      xǁCodecǁ_get_string_block__mutmut_42: a cache only saves work; missed, the codec computes the same bytes or strings again
      xǁCodecǁ_get_string_block__mutmut_43: a cache only saves work; missed, the codec computes the same bytes or strings again
      xǁCodecǁ_put_string__mutmut_8: a cache only saves work; missed, the codec computes the same bytes or strings again
      xǁCodecǁ_string_block__mutmut_1: a cache only saves work; missed, the codec computes the same bytes or strings again
      xǁCodecǁ_string_block__mutmut_2: a cache only saves work; missed, the codec computes the same bytes or strings again
      xǁCodecǁ_string_block__mutmut_5: a cache only saves work; missed, the codec computes the same bytes or strings again
      xǁCodecǁ_string_block__mutmut_10: a cache only saves work; missed, the codec computes the same bytes or strings again
      xǁCodecǁ_string_block__mutmut_20: a cache only saves work; missed, the codec computes the same bytes or strings again
      xǁCodecǁ_decode__mutmut_76: a header is every message's first field, at byte 4 of the payload, aligned already
      xǁCodecǁ_decode__mutmut_78: a header is every message's first field, at byte 4 of the payload, aligned already
      xǁCodecǁ_decode__mutmut_24: a sequence's data follows its 4-aligned count, where (4 - pos) and (4 + pos) agree modulo 1, 2, 4 and 8
      xǁCodecǁencode__mutmut_24: a sequence's data follows its 4-aligned count, where (4 - pos) and (4 + pos) agree modulo 1, 2, 4 and 8
  sumo_bridge/command_checks.py:
    tests: [test/test_command_checks.py]
    equivalent: {}
  rampgame_cav/strategy/network.py:
    tests: [test/test_policy_strategy.py]
    unreached:
      PolicyNetwork.observation_size: "@property: a weight matrix's shape"
      PolicyNetwork.hidden: "@property: the weight matrices' shapes"
    equivalent:
      xǁPolicyNetworkǁload__mutmut_7: numpy's np.load refuses pickles by default (allow_pickle None is falsy too)
      xǁPolicyNetworkǁload__mutmut_9: numpy's np.load refuses pickles by default
      xǁPolicyNetworkǁload__mutmut_16: a missing format read as "None" is no more the format than ""
      xǁPolicyNetworkǁload__mutmut_18: a missing format read as "None" is no more the format than ""
      xǁPolicyNetworkǁload__mutmut_21: a missing format read as "XXXX" is no more the format than ""
      xǁPolicyNetworkǁload__mutmut_86: numpy has no dtype kind X, so "XXiuXX" admits the same kinds as "iu"
  rampgame_learning/cloning.py:
    tests: [test/test_cloning.py]
    equivalent:
      x_fit_clone__mutmut_1: one epoch more of the fit's budget (a setting) changes its weights, not what it is
      x_fit_clone__mutmut_34: the one move demonstrated at logit 1 instead of 0 is still the only one above the absent
      x_fit_clone__mutmut_55: Adam is MLPClassifier's default solver
      x_fit_clone__mutmut_65: the fit raises no warning but the convergence one, so ignoring all of them is the same
      x_fit_clone__mutmut_115: scikit-learn's coefficients are float64 arrays already
      x_fit_clone__mutmut_117: scikit-learn's coefficients are float64 arrays already
      x_fit_clone__mutmut_120: scikit-learn's intercepts are float64 arrays already
      x_fit_clone__mutmut_122: scikit-learn's intercepts are float64 arrays already
      xǁDemonstrationsǁarrays__mutmut_10: numpy reads any negative size in reshape as the one to infer
  rampgame_learning/checkpoint.py:
    tests: [test/test_checkpoint.py]
    equivalent:
      xǁCheckpointǁsave__mutmut_10: the temporary file may have any name beside the checkpoint, since it is renamed onto it
      xǁCheckpointǁsave__mutmut_11: the temporary file may have any name beside the checkpoint, since it is renamed onto it
