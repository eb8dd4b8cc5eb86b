"""planar10's joint actuators: geared motors, and the implicit PD's gains.

Every pitch joint of planar10 is a DC motor behind a strain-wave reduction:
``planar10.sdf`` holds the rotor inertia (motor side) and gear ratio of each
joint as ``drake:rotor_inertia`` and ``drake:gear_ratio``, with their source
(a maxon RE 40 and a Harmonic Drive CSF-20 at 160:1, the class of a research
biped of Shibuya Table I's size), and Drake's parser gives them to the
joint's actuator. ``ReadDrive`` reads them back for the analysis.

Ratios of 100 to 160 are the usual choice for hip, knee and ankle pitch at
this size; 160 puts the walk's peak joint torque (about 75 N m) at 0.47 N m
on the motor, inside an RE 40's peak range. The reflected inertia a joint
adds, ratio^2 x rotor inertia, is 160^2 x 3.35e-5 = 0.86 kg m^2: more than
the swing foot (0.013 kg m^2 about the ankle), the calf (0.48) or the
thigh (1.1 to 2.0 kg m^2 about the hip) and a tenth of the whole body about
the stance ankle (up to 9.7 kg m^2). That is what keeps the inertia a joint
sees within the stable band of a disturbance observer with a constant
nominal inertia (``systems/control/joint_servo``).

Drake models it: a JointActuator's rotor inertia and gear ratio add ratio^2
x rotor inertia to the joint's diagonal of the mass matrix, implicit in the
discrete solver. The actuation input stays the joint-side torque (N m).

Shibuya Table II's gains (K_p = 2500, K_v = 100) act with a disturbance
observer, so they are acceleration gains (1/s^2, 1/s: critically damped at
50 rad/s). ``TABLE_II_GAINS`` reads the same numbers as the torque gains of
Drake's implicit PD (N m/rad, N m s/rad), the servo planar10 ran on before
it had motors; it remains for comparison (``joint_servo``).
"""

import dataclasses
import xml.etree.ElementTree as ET
from pathlib import Path

from pydrake.multibody.tree import PdControllerGains

TABLE_II_GAINS = PdControllerGains(p=2500.0, d=100.0)

# The joint elements Drake's parser reads, drake:rotor_inertia and
# drake:gear_ratio, in the namespace the file declares for the prefix.
DRAKE_NAMESPACE = "http://drake.mit.edu"
DRIVE_TAGS = tuple(
    f"{{{DRAKE_NAMESPACE}}}{name}" for name in ("rotor_inertia", "gear_ratio")
)


@dataclasses.dataclass
class Planar10Drive:
    """The geared motor of one joint.

    Args:
        rotor_inertia: kg m^2, everything turning at motor speed (rotor and
            wave generator), about the motor axis.
        gear_ratio: motor turns per joint turn [-].
    """

    rotor_inertia: float
    gear_ratio: float

    def reflected_inertia(self) -> float:
        """kg m^2, the inertia the joint sees from the motor side."""
        return self.gear_ratio**2 * self.rotor_inertia


def ReadDrive(model_file: Path) -> Planar10Drive:
    """The drive of the revolute joints of ``model_file`` (an SDFormat file);
    they must all have the same one.

    Raises:
        ValueError: when a revolute joint has no drive or two differ.
    """
    root = ET.parse(model_file).getroot()
    drives = set()
    for joint in root.iter("joint"):
        if joint.get("type") != "revolute":
            continue
        values = [joint.findtext(tag) for tag in DRIVE_TAGS]
        if None in values:
            raise ValueError(f"{model_file}: joint {joint.get('name')} has no drive")
        drives.add(tuple(float(v) for v in values))
    if len(drives) != 1:
        raise ValueError(f"{model_file}: the revolute joints' drives differ")
    return Planar10Drive(*drives.pop())


def SetDrives(actuators, drive: Planar10Drive | None) -> None:
    """Gives every actuator ``drive``'s rotor inertia and gear ratio (the
    model's defaults); None leaves direct drives (no reflected inertia)."""
    drive = drive or Planar10Drive(rotor_inertia=0.0, gear_ratio=1.0)
    for actuator in actuators:
        actuator.set_default_rotor_inertia(drive.rotor_inertia)
        actuator.set_default_gear_ratio(drive.gear_ratio)
