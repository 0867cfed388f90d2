# zeus_dbw: the default profile, for a car fitted with the zeus by-wire ECU (dbc/zeus_dbw.dbc).
# Format: docs/vehicle.md. Every command message listed here is the daemon's TX whitelist;
# every report message is checked (counter, checksum, rate) by the safety core.
name: zeus_dbw
description: zeus by-wire ECU, road-wheel angle steering, acceleration + brake requests
dbc: ../../dbc/zeus_dbw.dbc   # relative to this file; zeusd.yaml vehicle.dbc overrides it
# The zeus ECU takes its command messages cyclic-and-on-event: zeusd sends them as soon as a fresh
# command arrives (never closer than half a period, see docs/zeusd.md), not only on its tick.
tx_timing: on_command

longitudinal:
  # The ECU blends propulsion and regeneration down to this; the friction brake the rest.
  propulsion_min_mps2: -1.0

limits:
  # The ECU takes the road-wheel angle: steer_ratio 1 makes the core's limits road-wheel too.
  wheelbase_m: 2.7
  steer_ratio: 1.0
  steer_angle_max_rad: 0.55            # inside the DBC range [-1, 1] and the 0.6 rad stop
  steer_rate_table:                     # [speed_mps, max road-wheel rate rad/s]
    - [0.0, 0.6]
    - [5.0, 0.4]
    - [15.0, 0.15]
    - [30.0, 0.06]
  lat_accel_max_mps2: 3.0               # ISO 11270 / UN R79
  lat_jerk_max_mps3: 5.0
  accel_max_mps2: 2.0
  accel_min_mps2: -3.5
  jerk_up_max_mps3: 2.5
  jerk_down_max_mps3: 5.0
  speed_max_mps: 30.0
  brake_decel_max_mps2: 4.0
  brake_hold_decel_mps2: 1.5
  safe_stop_decel_mps2: -2.4
  park_after_standstill_s: 2.0
  command_timeout_ms: 100
  feedback_lag_periods: 10
  override_steer_torque_nm: 3.0
  override_brake_pedal: 0.05
  override_accel_pedal: 0.05
  ecu_enable_grace_ms: 100              # DbwEnabled must follow EnableRequest within this
  plausible_decel_mps2: 12.0            # no speed source may fall faster than this
  speed_mismatch_mps: 1.5               # VehicleSpeed vs mean wheel speed: max(1.5, 10 %)
  speed_mismatch_fraction: 0.1
  speed_mismatch_debounce_ms: 100

# min_interval_ms: the allowed transmit rate the safety core enforces (a frame sooner faults).
# Half the DBC cycle: zeusd steps on command at most every half control period.
commands:
  DBW_EnableCmd:
    min_interval_ms: 10
    counter: Counter
    checksum: {signal: Checksum, scheme: crc8_j1850}
    fields:
      EnableRequest: enable
      ClearFaults: {value: 0}
  DBW_SteeringCmd:
    min_interval_ms: 5
    counter: Counter
    checksum: {signal: Checksum, scheme: crc8_j1850}
    fields:
      SteerAngleCmd: steer_angle_rad
      SteerRateLimit: steer_rate_limit_radps   # the ECU's own guard: the core's fastest rate
      SteerCmdActive: steer_active
  DBW_AccelCmd:
    min_interval_ms: 5
    counter: Counter
    checksum: {signal: Checksum, scheme: crc8_j1850}
    fields:
      AccelCmd: propulsion_mps2
      TorqueCmd: {value: 0}
      LongMode: {value: 0}              # 0 = follow AccelCmd
      LongCmdActive: long_active
  DBW_BrakeCmd:
    min_interval_ms: 10
    counter: Counter
    checksum: {signal: Checksum, scheme: crc8_j1850}
    fields:
      BrakeDecelCmd: brake_decel_mps2
      BrakeHold: brake_hold
      BrakeCmdActive: brake_active
  DBW_GearCmd:
    min_interval_ms: 25
    counter: Counter
    checksum: {signal: Checksum, scheme: crc8_j1850}
    fields:
      GearRequest: {from: gear, map: {none: 0, park: 1, reverse: 2, neutral: 3, drive: 4}}

reports:
  DBW_SteeringReport:
    counter: Counter
    checksum: {signal: Checksum, scheme: crc8_j1850}
    fields:
      SteerAngle: steer_angle_rad
      SteerRate: steer_rate_radps
      DriverTorque: driver_torque_nm
      SteerEnabled: steer_enabled
      SteerFault: {to: fault, fault: steer}
  DBW_WheelSpeedReport:
    counter: Counter
    checksum: {signal: Checksum, scheme: crc8_j1850}
    fields:
      WheelSpeedFL: wheel_speed_fl_mps
      WheelSpeedFR: wheel_speed_fr_mps
      WheelSpeedRL: wheel_speed_rl_mps
      WheelSpeedRR: wheel_speed_rr_mps
  DBW_SpeedReport:
    counter: Counter
    checksum: {signal: Checksum, scheme: crc8_j1850}
    fields:
      VehicleSpeed: speed_mps
      LongAccel: long_accel_mps2
      YawRate: yaw_rate_radps
  DBW_PedalReport:
    counter: Counter
    checksum: {signal: Checksum, scheme: crc8_j1850}
    fields:
      AccelPedal: {to: accel_pedal, scale: 0.01}   # % -> 0..1
      BrakePedal: {to: brake_pedal, scale: 0.01}
      BrakePressure: brake_pressure_bar
      AccelPedalPressed: override_accel
      BrakePedalPressed: override_brake
  DBW_GearReport:
    counter: Counter
    checksum: {signal: Checksum, scheme: crc8_j1850}
    fields:
      Gear: {to: gear, map: {none: 0, park: 1, reverse: 2, neutral: 3, drive: 4}}
      GearRequestRejected: gear_rejected
      GearRejectReason: gear_reject_reason
  DBW_Status:
    counter: Counter
    checksum: {signal: Checksum, scheme: crc8_j1850}
    fields:
      DbwEnabled: dbw_enabled
      SteerEnabled: steer_enabled
      LongEnabled: long_enabled
      BrakeEnabled: brake_enabled
      OverrideSteer: override_steer
      OverrideAccel: override_accel
      OverrideBrake: override_brake
      FaultSteer: {to: fault, fault: steer}
      FaultAccel: {to: fault, fault: accel}
      FaultBrake: {to: fault, fault: brake}
      FaultGear: {to: fault, fault: gear}
      FaultCmdTimeout: {to: fault, fault: cmd_timeout}
      FaultCmdCounter: {to: fault, fault: cmd_counter}
      FaultCmdChecksum: {to: fault, fault: cmd_checksum}
      EcuState: ecu_state
