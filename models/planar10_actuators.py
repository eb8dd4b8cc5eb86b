"""planar10's joint actuators: geared motors, and the implicit PD's gains.

Every pitch joint of a research biped of Shibuya Table I's size (38.4 kg,
0.3 m thigh and calf) is a DC motor behind a strain-wave reduction. planar10
takes the figures of that class, the same on all six joints:

- motor: maxon RE 40 (40 mm, 150 W, graphite brushes), rotor inertia
  142 g cm^2 = 1.42e-5 kg m^2 (maxon motor catalogue, RE 40 data sheet);
- reduction: Harmonic Drive CSF-20 cup-type component set at ratio 160;
  its wave generator turns with the motor and adds 0.193e-4 kg m^2 on the
  motor side (Harmonic Drive CSF/CSG catalogue, moment of inertia of size
  20).

Ratios of 100 to 160 are the usual choice for hip, knee and ankle pitch at
this size; 160 puts the walk's peak joint torque (about 70 N m) at 0.45 N m
on the motor, inside an RE 40's peak range. The reflected inertia a joint
adds, ratio^2 x rotor inertia, is then 160^2 x 3.35e-5 = 0.86 kg m^2: more
than the swing foot (0.013 kg m^2 about the ankle), the calf (0.48) or the
thigh (1.1 to 2.0 kg m^2 about the hip) and a tenth of the whole body about
the stance ankle (up to 9.7 kg m^2). That is what keeps the inertia a joint
sees within the stable band of a disturbance observer with a constant
nominal inertia (``systems/control/joint_servo``).

Drake models it: a JointActuator's rotor inertia (motor side) and gear ratio
add ratio^2 x rotor inertia to the joint's diagonal of the mass matrix,
implicit in the discrete solver. The actuation input stays the joint-side
torque (N m).

Shibuya Table II's gains (K_p = 2500, K_v = 100) act with a disturbance
observer, so they are acceleration gains (1/s^2, 1/s: critically damped at
50 rad/s). ``TABLE_II_GAINS`` reads the same numbers as the torque gains of
Drake's implicit PD (N m/rad, N m s/rad), the servo planar10 ran on before
it had motors; it remains for comparison (``joint_servo``).
"""

import dataclasses

from pydrake.multibody.tree import PdControllerGains

TABLE_II_GAINS = PdControllerGains(p=2500.0, d=100.0)

RE40_ROTOR_INERTIA = 1.42e-5  # kg m^2, maxon RE 40, 150 W.
CSF20_WAVE_GENERATOR_INERTIA = 0.193e-4  # kg m^2, Harmonic Drive CSF-20.
HARMONIC_DRIVE_RATIO = 160.0  # -, output turns per motor turn, inverted.


@dataclasses.dataclass
class Planar10Drive:
    """The geared motor of one joint.

    Args:
        rotor_inertia: kg m^2, everything turning at motor speed (rotor and
            wave generator), about the motor axis.
        gear_ratio: motor turns per joint turn [-].
    """

    rotor_inertia: float = RE40_ROTOR_INERTIA + CSF20_WAVE_GENERATOR_INERTIA
    gear_ratio: float = HARMONIC_DRIVE_RATIO

    def reflected_inertia(self) -> float:
        """kg m^2, the inertia the joint sees from the motor side."""
        return self.gear_ratio**2 * self.rotor_inertia


def SetDrives(actuators, drive: Planar10Drive | None) -> None:
    """Gives every actuator ``drive``'s rotor inertia and gear ratio (the
    model's defaults); None leaves direct drives (no reflected inertia)."""
    drive = drive or Planar10Drive(rotor_inertia=0.0, gear_ratio=1.0)
    for actuator in actuators:
        actuator.set_default_rotor_inertia(drive.rotor_inertia)
        actuator.set_default_gear_ratio(drive.gear_ratio)
