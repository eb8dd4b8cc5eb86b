# The runs of benchmarks/humanoid_walk.py: each walk variant's
# HumanoidWalkOptions and each static test's BalanceOptions, by the fields
# that differ from their defaults (the walk: stabilizer on, sensor noise on,
# a 2 cm trunk CoM offset; the static tests: no model error, sensor noise on,
# the ZMP step held 20 s). The benchmark turns the replay off.
walks:
  stabilizer (default): {}
  no stabilizer: {stabilizer: false}
  ZMP loop only: {attitude_control: false}
  attitude loop only: {zmp_control: false}
  stabilizer, no sensor noise: {sensor_noise: false}
  stabilizer, no model error: {com_offset: [0.0, 0.0]}
  no stabilizer, no model error: {stabilizer: false, com_offset: [0.0, 0.0]}
  no stabilizer, no model error, no noise (the nominal open loop):
    {stabilizer: false, com_offset: [0.0, 0.0], sensor_noise: false}
static_tests:
  ankle 5 deg 0.1 Hz, stabilizer:
    {excite: ankle, amplitude_deg: 5, frequency_hz: 0.1, cycles: 1}
  ankle 5 deg 0.1 Hz, stabilizer, no noise:
    {excite: ankle, amplitude_deg: 5, frequency_hz: 0.1, cycles: 1, sensor_noise: false}
  ankle 5 deg 0.1 Hz, off:
    {excite: ankle, amplitude_deg: 5, frequency_hz: 0.1, cycles: 1, stabilizer: false}
  ankle 5 deg 0.2 Hz, stabilizer:
    {excite: ankle, amplitude_deg: 5, frequency_hz: 0.2, cycles: 1}
  ankle 5 deg 0.2 Hz, off:
    {excite: ankle, amplitude_deg: 5, frequency_hz: 0.2, cycles: 1, stabilizer: false}
  hip 3 deg 0.5 Hz, stabilizer:
    {excite: hip, amplitude_deg: 3, frequency_hz: 0.5, cycles: 2, settle_time: 2.0}
  hip 3 deg 0.5 Hz, stabilizer, no noise:
    {excite: hip, amplitude_deg: 3, frequency_hz: 0.5, cycles: 2, settle_time: 2.0, sensor_noise: false}
  hip 3 deg 0.5 Hz, off:
    {excite: hip, amplitude_deg: 3, frequency_hz: 0.5, cycles: 2, settle_time: 2.0, stabilizer: false}
  ZMP step 3 cm, stabilizer:
    {excite: zmp-step, amplitude_m: 0.03}
  ZMP step 3 cm, stabilizer, no noise:
    {excite: zmp-step, amplitude_m: 0.03, sensor_noise: false}
