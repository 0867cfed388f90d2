# gm_global_a: a Chevrolet Bolt (GM Global-A powertrain bus) driven through the messages
# openpilot uses: ASCMLKASteeringCmd (0x180), ASCMGasRegenCmd (0x2CB), EBCMFrictionBrakeCmd
# (0x315); gear read from ECMPRDNL2 (0x1F5). The DBC is opendbc's, given by the user:
#   zeusd.yaml:  vehicle: {profile: ../profiles/gm_global_a.yaml, dbc: /path/to/opendbc/gm_global_a_powertrain.dbc}
#   zeus-vehicle-sim --profile gm_global_a --dbc /path/to/gm_global_a_powertrain.dbc
# opendbc's GM DBC has no GenMsgCycleTime, so every message states cycle_ms here. The numbers
# in the tables and the hook are openpilot's published Bolt tuning and panda's GM limits
# (see docs/vehicle.md); nothing here is GM-specific code.
name: gm_global_a
description: Chevrolet Bolt EV/EUV (GM Global-A), torque steering, gas/regen + friction brake
# Not shipped here: zeusd and zeus-vehicle-sim refuse to start without it (--dbc, vehicle.dbc).
dbc_supplied_by_user: opendbc's gm_global_a_powertrain.dbc
# opendbc's file has a VAL_ for a signal it does not define; load it leniently (warnings).
dbc_strict: false
# GM's ECUs check the command messages' cycle time: frames go out on the control tick only.
tx_timing: periodic

longitudinal:
  # Regen serves decelerations down to -1 m/s^2 (openpilot's max_regen_acceleration on EVs);
  # beyond that the friction brake.
  propulsion_min_mps2: -1.0

limits:
  # The Bolt reports the steering-wheel angle: the core works in steering-wheel radians.
  wheelbase_m: 2.6
  steer_ratio: 16.8
  steer_angle_max_rad: 7.0
  steer_rate_table:
    - [0.0, 7.0]
    - [5.0, 4.0]
    - [15.0, 1.5]
    - [30.0, 0.6]
  lat_accel_max_mps2: 3.0
  lat_jerk_max_mps3: 5.0
  accel_max_mps2: 2.0
  accel_min_mps2: -3.5
  jerk_up_max_mps3: 2.5
  jerk_down_max_mps3: 5.0
  speed_max_mps: 30.0
  brake_decel_max_mps2: 3.0
  command_timeout_ms: 100
  feedback_lag_periods: 10
  override_steer_torque_nm: 1.0      # openpilot's GM steeringPressed threshold
  override_brake_pedal: 0.03         # panda: brake pressed at BrakePedalPosition >= 8 of 255
  override_accel_pedal: 0.003        # panda: gas pressed at any non-zero AcceleratorPedal2

hooks:
  # The EPS takes a torque: close a proportional loop on the measured angle, with panda's
  # GM torque limits (units: LKASteeringCmd raw; driver torque in 0.01 Nm like panda).
  steer_torque_from_angle:
    kp_per_rad: 150          # stable with the EPS lag: ~0.24 s closed-loop time constant
    max_torque: 300
    max_rate_up: 10
    max_rate_down: 15
    driver_allowance: 65
    driver_factor: 4
    driver_torque_per_nm: 100

# min_interval_ms: the allowed transmit rate the safety core enforces (a frame sooner faults):
# half the cycle, what zeusd's scheduler guarantees (no step sooner than half a control period
# after the previous one) when a late or watchdog step shifts the cycle.
commands:
  ASCMLKASteeringCmd:
    cycle_ms: 20
    min_interval_ms: 10
    counter: RollingCounter
    checksum: {signal: LKASteeringCmdChecksum, scheme: gm_lkas_steer_12bit}
    fields:
      LKASteeringCmdActive: steer_active
      LKASteeringCmd: {from: steer_torque, raw: true}
  ASCMGasRegenCmd:
    cycle_ms: 40
    min_interval_ms: 20
    counter: RollingCounter
    checksum: {signal: GasRegenChecksum, scheme: gm_gas_regen}
    fields:
      GasRegenCmdActive: long_active
      GasRegenAccType: {value: 1}
      GasRegenFullStopActive: standstill_hold
      # openpilot GAS_LOOKUP: [max regen accel, 0, ACCEL_MAX] -> [MAX_ACC_REGEN, ZERO_GAS, MAX_GAS]
      GasRegenCmd: {from: propulsion_mps2, raw: true, table: [[-1.0, 1404], [0.0, 2048], [2.0, 3072]]}
  EBCMFrictionBrakeCmd:
    cycle_ms: 40
    min_interval_ms: 20
    counter: RollingCounter
    checksum: {signal: FrictionBrakeChecksum, scheme: gm_friction_brake}
    fields:
      FrictionBrakeMode: {from: brake_state, map: {released: 1, braking: 10, holding: 13}}
      # openpilot BRAKE_LOOKUP: 0..3 m/s^2 beyond regen -> 0..MAX_BRAKE 400, sent negated
      FrictionBrakeCmd: {from: brake_decel_mps2, raw: true, table: [[0.0, 0], [3.0, -400]]}

reports:
  PSCMSteeringAngle:
    cycle_ms: 10
    fields:
      SteeringWheelAngle: {to: steer_angle_rad, scale: 0.017453292519943295}   # deg -> rad
      SteeringWheelRate: {to: steer_rate_radps, scale: 0.017453292519943295}
  PSCMStatus:
    cycle_ms: 10
    counter: RollingCounter
    fields:
      LKADriverAppldTrq: driver_torque_nm
      LKATorqueDeliveredStatus: {to: dbw_enabled, map: {0: [0, 2, 3], 1: 1}}
  ECMVehicleSpeed:
    cycle_ms: 20
    fields:
      VehicleSpeed: {to: speed_mps, scale: 0.44704}                # mph -> m/s
  EBCMWheelSpdFront:
    cycle_ms: 20
    fields:
      FLWheelSpd: {to: wheel_speed_fl_mps, scale: 0.2777777777777778}   # km/h -> m/s
      FRWheelSpd: {to: wheel_speed_fr_mps, scale: 0.2777777777777778}
  EBCMWheelSpdRear:
    cycle_ms: 20
    fields:
      RLWheelSpd: {to: wheel_speed_rl_mps, scale: 0.2777777777777778}
      RRWheelSpd: {to: wheel_speed_rr_mps, scale: 0.2777777777777778}
  EBCMBrakePedalPosition:
    cycle_ms: 10
    fields:
      BrakePedalPosition: {to: brake_pedal, scale: 0.00392156862745098}   # 0..255 -> 0..1
  AcceleratorPedal2:
    cycle_ms: 20
    fields:
      AcceleratorPedal2: {to: accel_pedal, scale: 0.003937007874015748}   # 0..254 -> 0..1
  ECMPRDNL2:
    cycle_ms: 40
    fields:
      PRNDL2: {to: gear, map: {park: 1, reverse: 2, neutral: 3, drive: [4, 5, 6, 7]}}
