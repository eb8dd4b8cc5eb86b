"""Measured ZMP from the ankle force/torque sensors.

Kaynov, Souères, Pierro and Balaguer, "A practical decoupled stabilizer for
joint-position controlled humanoid robots", Sec. V: the "ZMP Computational
module" turns the two six-axis F/T readings into the actual ZMP.
`ZmpFromFootWrenches` samples `FootWrenchSensor` (systems/sensors/ft_sensor.py)
and makes per-foot CoPs and the total ZMP in world from the samples; `ContactZmp`
(systems/sensors/contact_zmp.py) is the ground truth it estimates.

Derivation. Let S be the sensor frame (at the ankle, axes of the foot) and w_S =
(tau, f) the wrench the foot exerts on the ankle, at So, as the sensor reads it
(standing, f_z > 0 is the load carried). The sensor does not see the foot parts
below it (mass m, CoM Cm); quasi-statically, Newton and Euler for them give the
ground wrench on the foot, at So, in world axes:

    f_G = R_WS f - m g_W,      tau_G = R_WS tau - p_SoCm_W x (m g_W).

Its moment about O = (0, 0, z_ground) is N = tau_G + (p_WSo - p_WO) x f_G, and
the CoP is the point of the ground plane where N has no horizontal part:

    x_cop = -N_y / f_Gz = x_S - (tau_Gy + d f_Gx) / f_Gz
    y_cop =  N_x / f_Gz = y_S + (tau_Gx - d f_Gy) / f_Gz,   d = z_S - z_ground.

For a flat foot with the sensor at height d above the sole and m = 0 this is the
textbook p_x = -(tau_y + f_x d) / f_z, p_y = (tau_x - f_y d) / f_z in S (the sign
of the wrench cancels in the ratios; it matters only with the mass term). The
total ZMP sums N and f_Gz over the loaded feet (f_Gz above a threshold), so a
lightly loaded foot adds its moment, not an ill-conditioned CoP. Swing-foot
inertia (m a, which the paper blames for OpenHRP's false ZMP peaks) is not
modelled; the threshold keeps the airborne foot out.
"""

import dataclasses

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from zmpwalk.models.contact import GROUND_HEIGHT, LOADED_FOOT_FORCE
from zmpwalk.models.robot_figures import bodies_below
from zmpwalk.models.robot_file import SIDES
from zmpwalk.systems.sensors.ft_sensor import FootWrenchSensor


@dataclasses.dataclass
class ZmpFromFootWrenchesParams:
    """Args:
    force_threshold: N, a foot whose ground normal force is not above this
        is unloaded and left out (models.contact.LOADED_FOOT_FORCE: it keeps
        out the inertial load of the swinging parts below the sensor).
    ground_height: m, z of the flat ground in world.
    compensate_mass_below_sensor: add the static weight of the foot parts
        below the sensor (1 kg per foot on the humanoid). Without it the CoP
        of a loaded foot is off by up to (m g / f_z) |x_cop - x_Cm|.
    """

    force_threshold: float = LOADED_FOOT_FORCE
    ground_height: float = GROUND_HEIGHT
    compensate_mass_below_sensor: bool = True


class ZmpFromFootWrenches(LeafSystem):
    """Per-foot CoP and total ZMP in world from the two sensor wrenches.

    It samples the F/T sensors and the body poses every ``period`` from
    ``offset`` on (and at the start) and holds its outputs until the next
    sample, so each sample is computed once whoever reads it (at the
    control period, half a plant step before the controller's tick:
    ``humanoid_options``). When no foot is loaded,
    zmp_valid is 0 and zmp_measured is the midpoint of the two sensor
    origins projected on the ground (never NaN); an unloaded foot's CoP is
    its sensor origin projected on the ground.

    .. pydrake_system::

        name: ZmpFromFootWrenches
        input_ports:
        - wrenches
        - body_poses
        output_ports:
        - zmp_measured
        - zmp_valid
        - cop_right
        - cop_left
        - foot_normal_forces

    wrenches: the two sensors' readings, [right (6); left (6)]
    (FootWrenchSensor's ``wrenches``). zmp_measured, cop_right, cop_left: [x,
    y] in world, m. zmp_valid: [1.0] or [0.0]. foot_normal_forces: [right,
    left] ground normal force on each foot, N.

    Args:
        plant: the finalized MultibodyPlant (read in the constructor only).
        robot: HumanoidHandles (ft_sensor_frame per side).
        params: ZmpFromFootWrenchesParams.
        period: s, the sample period (the sensors').
        offset: s, the first periodic sample's time (the sensors').
    """

    def __init__(self, plant, robot, params=None, *, period, offset):
        super().__init__()
        params = params or ZmpFromFootWrenchesParams()
        self._threshold = params.force_threshold
        self._z_ground = params.ground_height
        context = plant.CreateDefaultContext()
        g_W = plant.gravity_field().gravity_vector()
        assert g_W[0] == 0.0 and g_W[1] == 0.0, "gravity must be along -z"
        bodies, rotations, points, weights = [], [], [], []
        for side in SIDES:
            frame = robot.ft_sensor_frame[side]
            X_WS = frame.CalcPoseInWorld(context)
            below = bodies_below(plant, robot.ft_sensor_joints[side].child_body())
            mass = sum(b.get_mass(context) for b in below)
            p_WCm = sum(
                b.get_mass(context)
                * b.EvalPoseInWorld(context).multiply(
                    b.CalcCenterOfMassInBodyFrame(context)
                )
                for b in below
            )
            p_SCm = X_WS.inverse().multiply(p_WCm / mass)
            if not params.compensate_mass_below_sensor:
                mass = 0.0
            X_BS = frame.GetFixedPoseInBodyFrame()
            bodies.append(int(frame.body().index()))
            rotations.append(X_BS.rotation().matrix())
            points.append([X_BS.translation(), X_BS.multiply(p_SCm)])
            weights.append(-mass * g_W[2])  # m g, N
        self._bodies = bodies
        # R_BS^T per foot, to turn the readings' rows into body axes (None
        # when both sensors are aligned with their bodies).
        self._R_SB = None
        if not all(np.array_equal(R, np.eye(3)) for R in rotations):
            self._R_SB = np.array([R.T for R in rotations])
        self._points_B = np.array(points)  # [foot, (p_BSo, p_BCm), xyz]
        self._weights = weights
        self._wrenches_port = self.DeclareVectorInputPort("wrenches", 12)
        self._body_poses_port = self.DeclareAbstractInputPort(
            "body_poses",
            AbstractValue.Make([plant.world_body().EvalPoseInWorld(context)]),
        )
        self._zmp, self._valid, *self._cops, self._forces = (
            self.DeclareDiscreteState(size) for size in (2, 1, 2, 2, len(SIDES))
        )
        self._zmp_port = self.DeclareStateOutputPort("zmp_measured", self._zmp)
        self._valid_port = self.DeclareStateOutputPort("zmp_valid", self._valid)
        self._cop_ports = [
            self.DeclareStateOutputPort(f"cop_{s}", g)
            for s, g in zip(SIDES, self._cops)
        ]
        self._foot_forces_port = self.DeclareStateOutputPort(
            "foot_normal_forces", self._forces
        )
        self.DeclarePeriodicDiscreteUpdateEvent(period, offset, self._sample)
        self.DeclareInitializationDiscreteUpdateEvent(self._sample)

    def get_wrenches_input_port(self):
        return self._wrenches_port

    def get_body_poses_input_port(self):
        return self._body_poses_port

    def get_zmp_measured_output_port(self):
        return self._zmp_port

    def get_zmp_valid_output_port(self):
        return self._valid_port

    def get_cop_output_port(self, side):
        return self._cop_ports[SIDES.index(side)]

    def get_foot_normal_forces_output_port(self):
        return self._foot_forces_port

    def _sample(self, context, state):
        zmp = state.get_mutable_value(self._zmp)
        valid = state.get_mutable_value(self._valid)
        forces = state.get_mutable_value(self._forces)
        poses = self._body_poses_port.Eval(context)
        wrenches = self._wrenches_port.Eval(context).reshape(2, 2, 3)
        if self._R_SB is not None:
            wrenches = wrenches @ self._R_SB
        # One product per foot gives tau, f, p_BSo and p_BCm in world axes;
        # then Python floats (numpy scalars would cost more than the math).
        X_WB = np.array([poses[body].GetAsMatrix34() for body in self._bodies])
        rows = np.concatenate((wrenches, self._points_B), axis=1)
        world = (rows @ X_WB[:, :, :3].transpose(0, 2, 1)).tolist()
        origins = X_WB[:, :, 3].tolist()
        N_x = N_y = f_z = 0.0
        x_mid = y_mid = 0.0
        for i, weight in enumerate(self._weights):
            (tx, ty, _), (fx, fy, fz), p_BS, p_BCm = world[i]
            x0, y0, z0 = origins[i]
            x, y, z = x0 + p_BS[0], y0 + p_BS[1], z0 + p_BS[2]
            # Ground wrench at So: add the weight of the parts below the sensor,
            # at p_SoCm = p_BCm - p_BSo.
            fz += weight
            tx += weight * (p_BCm[1] - p_BS[1])
            ty -= weight * (p_BCm[0] - p_BS[0])
            d = z - self._z_ground
            x_mid, y_mid = x_mid + 0.5 * x, y_mid + 0.5 * y
            nx = tx + y * fz - d * fy  # moment about (0, 0, z_ground)
            ny = ty + d * fx - x * fz
            forces[i] = fz
            cop = state.get_mutable_value(self._cops[i])
            if fz > self._threshold:
                cop[0], cop[1] = -ny / fz, nx / fz
                N_x, N_y, f_z = N_x + nx, N_y + ny, f_z + fz
            else:
                cop[0], cop[1] = x, y
        if f_z > 0.0:
            zmp[0], zmp[1], valid[0] = -N_y / f_z, N_x / f_z, 1.0
        else:
            zmp[0], zmp[1], valid[0] = x_mid, y_mid, 0.0


def AddFootWrenchZmp(
    builder,
    plant,
    robot,
    sensor_params=None,
    zmp_params=None,
    name_prefix="",
    duration=None,
    *,
    period,
    offset,
    seed,
):
    """Adds FootWrenchSensor (its noise drawn before a run of ``duration``
    s, if given) and ZmpFromFootWrenches, wired to `plant`; the ZMP samples
    the sensors every ``period`` s from ``offset`` s on (FootWrenchSensor's
    period and offset), the noise from ``seed``.

    Returns:
        (sensor, zmp): the two systems, named "foot_wrench_sensor" and
        "zmp_from_foot_wrenches" after ``name_prefix`` (which tells a second
        pair in one builder from the first).
    """
    sensor = builder.AddNamedSystem(
        f"{name_prefix}foot_wrench_sensor",
        FootWrenchSensor(
            robot.ft_sensor_joint_index,
            sensor_params,
            duration,
            period=period,
            offset=offset,
            seed=seed,
        ),
    )
    zmp = builder.AddNamedSystem(
        f"{name_prefix}zmp_from_foot_wrenches",
        ZmpFromFootWrenches(plant, robot, zmp_params, period=period, offset=offset),
    )
    builder.Connect(
        plant.get_reaction_forces_output_port(),
        sensor.get_reaction_forces_input_port(),
    )
    builder.Connect(sensor.get_wrenches_output_port(), zmp.get_wrenches_input_port())
    builder.Connect(plant.get_body_poses_output_port(), zmp.get_body_poses_input_port())
    return sensor, zmp
