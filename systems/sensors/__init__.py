"""Sensors: the ankle F/T sensors and the ZMP they measure, the ZMP from the
plant's contact results, the chest IMU's noise and the attitude filter, the
fall detector, and their helpers (seeded noise, cached outputs)."""

from zmpwalk.systems.sensors.attitude_estimator import (
    AddImuAttitudeEstimator,
    AttitudeEstimator,
    AttitudeEstimatorParams,
    ImuAttitude,
)
from zmpwalk.systems.sensors.cached_outputs import DeclareCachedVectorOutputs
from zmpwalk.systems.sensors.contact_zmp import (
    CONTACT_ZMP_MIN_FORCE,
    AddContactZmp,
    ContactZmp,
)
from zmpwalk.systems.sensors.fall_detector import (
    AddFallDetector,
    FallDetector,
    QuaternionBaseTrunkPose,
)
from zmpwalk.systems.sensors.ft_sensor import FootWrenchSensor, FootWrenchSensorParams
from zmpwalk.systems.sensors.ft_zmp import (
    AddFootWrenchZmp,
    ZmpFromFootWrenches,
    ZmpFromFootWrenchesParams,
)
from zmpwalk.systems.sensors.imu_noise import (
    ImuNoise,
    ImuNoiseParams,
    TypicalMemsImuNoise,
)
from zmpwalk.systems.sensors.noise import CounterGaussian, DeclareGaussianScratch

__all__ = [
    "CONTACT_ZMP_MIN_FORCE",
    "AddContactZmp",
    "AddFallDetector",
    "AddFootWrenchZmp",
    "AddImuAttitudeEstimator",
    "AttitudeEstimator",
    "AttitudeEstimatorParams",
    "ContactZmp",
    "CounterGaussian",
    "DeclareCachedVectorOutputs",
    "DeclareGaussianScratch",
    "FallDetector",
    "FootWrenchSensor",
    "FootWrenchSensorParams",
    "ImuAttitude",
    "ImuNoise",
    "ImuNoiseParams",
    "QuaternionBaseTrunkPose",
    "TypicalMemsImuNoise",
    "ZmpFromFootWrenches",
    "ZmpFromFootWrenchesParams",
]
