"""The humanoid's two ankle force/torque sensors.

Kaynov, Souères, Pierro and Balaguer, "A practical decoupled stabilizer for
joint-position controlled humanoid robots", Sec. V: "two six-axis force-torque
[sensors] provide ... Fx, Fy, Fz, tau_x, tau_y, tau_z". `FootWrenchSensor`
reads the two F/T welds of the humanoid from the plant's reaction forces,
with noise, bias and saturation; `ZmpFromFootWrenches`
(systems/sensors/ft_zmp.py) samples them at the control period and turns
the samples into the measured ZMP.
"""

import dataclasses

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.math import SpatialForce
from pydrake.systems.framework import LeafSystem

from zmpwalk.models.robot_file import SIDES
from zmpwalk.systems.sensors.noise import (
    CounterGaussian,
    DeclareGaussianScratch,
    SampleIndex,
    white_noise_std,
)

_FT_NOISE_STREAM = 1  # Philox key word separating the F/T noise from the IMU's


@dataclasses.dataclass
class FootWrenchSensorParams:
    """The two ankle F/T sensors. Wrenches are [tau (N m); f (N)], Drake's
    SpatialForce order. When it is read, and its noise's seed, are the
    run's (``FootWrenchSensor``'s period, offset and seed).

    Args:
        sample_period: s, the period the sensor itself samples at (1 kHz):
            a reading is one such sample, without an anti-aliasing filter,
            whatever the period it is read at.
        force_noise_density: N/sqrt(Hz), white noise per force axis; a
            reading's std is ``noise.white_noise_std`` of it at
            ``sample_period``.
        torque_noise_density: N m/sqrt(Hz), the same per torque axis.
        bias_right, bias_left: [N m x3, N x3], constant offsets of each sensor.
        force_limit: N, each force axis saturates at +-force_limit.
        torque_limit: N m, each torque axis saturates at +-torque_limit.
    """

    sample_period: float = 1e-3
    force_noise_density: float = 0.0
    torque_noise_density: float = 0.0
    bias_right: list[float] = dataclasses.field(default_factory=lambda: [0.0] * 6)
    bias_left: list[float] = dataclasses.field(default_factory=lambda: [0.0] * 6)
    force_limit: float = 2000.0
    torque_limit: float = 300.0


class FootWrenchSensor(LeafSystem):
    """The two ankle F/T sensors' readings, from the plant's reaction forces.

    Each output is the wrench the foot exerts on the ankle, at and in the
    sensor frame (minus the plant's reaction force on the foot): standing, its
    f_z is the load carried, positive. The reading at time t is clip(w +
    bias + std n_k): n_k are standard normals from the seed for the sample k
    that t falls in (sample 0 before ``offset``, sample k >= 1 from offset +
    (k - 1) period on), and std is the white-noise std of the densities at
    the sensor's own sample period (``noise.white_noise_std``): read every
    5 ms, a reading is one 1 kHz sample, as it is from a sensor without an
    anti-aliasing filter, and has that sample's variance.

    Stateless (direct feedthrough): whoever reads it samples it, at the
    sample instants (``ZmpFromFootWrenches`` does, with the same period and
    offset); between them the noise holds. ``wrenches`` is both readings,
    [right (6); left (6)], in one port (the ZMP reads them in one call);
    ``wrench_right`` and ``wrench_left`` are each one of them.

    .. pydrake_system::

        name: FootWrenchSensor
        input_ports:
        - reaction_forces
        output_ports:
        - wrenches
        - wrench_right
        - wrench_left

    Args:
        joint_indices: {"right": i, "left": j}, the F/T weld joints' indices
            into reaction_forces (HumanoidHandles.ft_sensor_joint_index).
        params: FootWrenchSensorParams.
        duration: s, how long the run is, or None: the noise of the samples
            up to then is drawn here, before the run (the same draws, read
            from a table); later samples draw theirs as they come.
        period: s, the period its consumer reads it at (a humanoid run's
            control period: ``humanoid_options.run_timing``).
        offset: s, the first periodic sample's time; sample k >= 1 is taken
            at offset + (k - 1) period (sample 0 at the start).
        seed: int, fixes the noise; same seed, same samples.
    """

    def __init__(
        self, joint_indices, params=None, duration=None, *, period, offset, seed
    ):
        super().__init__()
        params = params or FootWrenchSensorParams()
        self._joint_indices = [int(joint_indices[s]) for s in SIDES]
        self._sample_index = SampleIndex(period, offset)
        h = params.sample_period
        std = [white_noise_std(params.torque_noise_density, h)] * 3
        std += [white_noise_std(params.force_noise_density, h)] * 3
        self._noise_std = np.array(std * 2)
        self._has_noise = bool(np.any(self._noise_std > 0.0))
        self._bias = np.array([*params.bias_right, *params.bias_left], dtype=float)
        limit = [params.torque_limit] * 3 + [params.force_limit] * 3
        self._limit = np.array(limit * 2)
        self._reaction_forces_port = self.DeclareAbstractInputPort(
            "reaction_forces", AbstractValue.Make([SpatialForce()])
        )
        self._gaussian = DeclareGaussianScratch(self, seed, _FT_NOISE_STREAM, 12)
        self._noise_table = np.zeros((0, 12))
        if self._has_noise and duration is not None:
            gaussian = CounterGaussian(seed, _FT_NOISE_STREAM, 12)
            count = self._sample_index(duration) + 1
            self._noise_table = self._noise_std * gaussian.draw_range(0, count)
        depends = {self.all_input_ports_ticket(), self.time_ticket()}
        self._wrenches_port = self.DeclareVectorOutputPort(
            "wrenches", 12, self._calc, prerequisites_of_calc=depends
        )
        self._wrench_ports = [
            self.DeclareVectorOutputPort(
                f"wrench_{side}",
                6,
                lambda context, out, i=i: out.SetFromVector(
                    self._wrenches_port.Eval(context)[6 * i : 6 * i + 6]
                ),
                prerequisites_of_calc=depends,
            )
            for i, side in enumerate(SIDES)
        ]

    def get_reaction_forces_input_port(self):
        return self._reaction_forces_port

    def get_wrenches_output_port(self):
        """[right (6); left (6)]: both readings."""
        return self._wrenches_port

    def get_wrench_output_port(self, side):
        return self._wrench_ports[SIDES.index(side)]

    def _calc(self, context, output):
        wrenches = output.get_mutable_value()
        forces = self._reaction_forces_port.Eval(context)
        right, left = self._joint_indices
        wrenches[:6] = forces[right].get_coeffs()
        wrenches[6:] = forces[left].get_coeffs()
        np.subtract(self._bias, wrenches, out=wrenches)
        if self._has_noise:
            k = self._sample_index(context.get_time())
            if k < len(self._noise_table):
                wrenches += self._noise_table[k]
            else:
                wrenches += self._noise_std * self._gaussian.Eval(context).draw(k)
        # np.minimum/maximum: np.clip costs several us.
        np.minimum(wrenches, self._limit, out=wrenches)
        np.maximum(wrenches, -self._limit, out=wrenches)
