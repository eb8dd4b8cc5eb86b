"""What several tests share: Kajita's preview controller as a Drake
diagram (test_preview, test_planner_ports), and the planar10 IK test cases
(test_planar_ik, test_planar_ik_system): a synthetic walk of task
references, and forward kinematics by Drake's poses as the independent
reference. Test modules import them from here (``from conftest import ...``).
"""

import numpy as np
from pydrake.math import RigidTransform
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import AffineSystem, Demultiplexer
from scipy.interpolate import PchipInterpolator

from zmpwalk.models.planar10 import ANKLE_HEIGHT
from zmpwalk.systems.kinematics.planar_ik import PlanarIkTargets
from zmpwalk.systems.pattern.preview import (
    PreviewGains,
    preview_gains,
    preview_window_samples,
)


def MakePreviewController(
    dt: float,
    com_height: float,
    gravity: float = 9.81,
    preview_samples: int | None = None,
    integral: bool = False,
    *,
    Qe: float = 1.0,
    Qx: float = 0.0,
    R: float = 1e-6,
    tail: bool = False,
    com0=(0.0, 0.0),
    gains: PreviewGains | None = None,
) -> Diagram:
    """The preview controller and cart table as a Diagram around one
    discrete ``AffineSystem`` at period dt (s).

    .. pydrake_system::

        name: PreviewController
        input_ports:
        - zmp_preview
        output_ports:
        - com
        - com_v
        - com_a
        - zmp

    ``zmp_preview`` is ZmpReferenceSource's window of ``preview_samples`` =
    N + 1 samples p_ref(k..k+N), x values then y values (m). Connect a source
    built with the same ``preview_samples``; the default is
    ``preview_window_samples(dt)`` (1.6 s). ``com`` (m), ``com_v`` (m/s) and
    ``com_a`` (m/s^2) are [x, y, z] with z = z_c (its rates 0), ``zmp`` is
    the cart-table ZMP x - (z_c/g) x'' [x, y] (m), all those of sample k at
    t = k dt. The default state is at rest at com0 [x, y]
    (m). The other arguments are those of ``preview_gains``.
    """
    if gains is None:
        if preview_samples is None:
            preview_samples = preview_window_samples(dt)
        gains = preview_gains(
            dt,
            com_height,
            gravity,
            integral=integral,
            Qe=Qe,
            Qx=Qx,
            R=R,
            tail=tail,
            steps=preview_samples - 1,
        )
    elif preview_samples is not None and preview_samples != len(gains.Gw):
        raise ValueError(f"gains expect {len(gains.Gw)} preview samples")
    width = len(gains.Gw)
    n = len(gains.F)
    # State interleaves the axes: [x, y] of each realization state in turn.
    A = np.kron(gains.F, np.eye(2))
    B = np.zeros((2 * n, 2 * width))
    for axis in (0, 1):
        B[axis::2, axis * width : (axis + 1) * width] = gains.G @ gains.Gw[None, :]
    # Outputs: com, com_v, com_a as [x, y, z] (the first six states; z = z_c
    # with zero rates is the offset y0) and the ZMP C x.
    zmp_row = np.zeros((1, n))
    zmp_row[0, :3] = gains.C
    to_xyz = np.eye(3, 2)  # [x, y] -> [x, y, 0]
    C = np.vstack([np.kron(np.eye(3, n), to_xyz), np.kron(zmp_row, np.eye(2))])
    D = np.zeros((11, 2 * width))
    y0 = np.zeros(11)
    y0[2] = com_height
    builder = DiagramBuilder()
    law = builder.AddNamedSystem(
        "preview_law",
        AffineSystem(A, B, np.zeros(2 * n), C, D, y0, time_period=dt),
    )
    law.configure_default_state(gains.rest_state(com0).reshape(-1))
    split = builder.AddNamedSystem("split", Demultiplexer([3, 3, 3, 2]))
    builder.Connect(law.get_output_port(), split.get_input_port())
    builder.ExportInput(law.get_input_port(), "zmp_preview")
    for i, name in enumerate(("com", "com_v", "com_a", "zmp")):
        builder.ExportOutput(split.get_output_port(i), name)
    diagram = builder.Build()
    diagram.set_name("PreviewController")
    return diagram


# The planar10 IK test cases.
DT = 5e-3  # control period [s]
# The walk's CoG height [m]. 0.55 m is at the edge of planar10's reach with
# 0.25 m strides: the waist is then 0.70 m up, the hip 0.577 m of the legs'
# 0.60 m above the ankle, and the feet of a double support can be no more than
# about 0.17 m from the waist (test_planar_ik.test_cog_out_of_reach_is_reported).
COM_HEIGHT = 0.50
STRIDE = 0.25  # [m]
T_SINGLE, T_DOUBLE, T_START = 0.7, 0.3, 0.5  # [s]
LIFT, TOE_UP = 0.05, 0.1  # swing-foot apex height [m] and toe-up pitch [rad]
# (swing foot, start x, goal x): arcs of 0.25, 0.5 and 0.25 m.
STEPS = (
    ("right", 0.0, STRIDE),
    ("left", 0.0, 2 * STRIDE),
    ("right", STRIDE, 2 * STRIDE),
)
WALK_END = T_START + len(STEPS) * (T_SINGLE + T_DOUBLE) + 0.2
# CoG x through the feet's midpoint at each double support (C1, monotone).
COM_X = PchipInterpolator(
    [0.0, 0.35, 1.35, 2.35, 3.45, WALK_END], np.array([0, 0, 0.5, 1.5, 2, 2]) * STRIDE
)
COM_XV = COM_X.derivative()


def quintic(s):
    """Smoothstep 10 s^3 - 15 s^4 + 6 s^5 and its derivative."""
    return s**3 * (10 - 15 * s + 6 * s**2), 30 * s**2 * (1 - s) ** 2


def walk_targets(t: float) -> PlanarIkTargets:
    """The synthetic walk at time t: CoG 0.5 m forward at COM_HEIGHT +- 5 mm,
    trunk pitch +- 0.05 rad, three swing arcs with lift and toe-up, and
    double supports between them."""
    feet = {"left": 0.0, "right": 0.0}
    swing = None
    start = T_START
    for side, x0, x1 in STEPS:
        if start <= t < start + T_SINGLE:
            swing = (side, x0, x1, (t - start) / T_SINGLE)
            break
        if t >= start + T_SINGLE:
            feet[side] = x1
        start += T_SINGLE + T_DOUBLE
    foot = {side: np.array([x, 0.0, 0.0]) for side, x in feet.items()}
    foot_v = {side: np.zeros(3) for side in feet}
    if swing is not None:
        side, x0, x1, u = swing
        a, da = quintic(u)
        # sin^2 arcs: the foot leaves and lands at rest.
        arc, rate = np.sin(np.pi * u) ** 2, np.pi * np.sin(2 * np.pi * u)
        foot[side] = np.array([x0 + (x1 - x0) * a, LIFT * arc, TOE_UP * arc])
        foot_v[side] = np.array([(x1 - x0) * da, LIFT * rate, TOE_UP * rate])
        foot_v[side] /= T_SINGLE
    return PlanarIkTargets(
        com=np.array([COM_X(t), COM_HEIGHT + 0.005 * np.sin(2 * np.pi * t)]),
        com_v=np.array([COM_XV(t), 0.005 * 2 * np.pi * np.cos(2 * np.pi * t)]),
        trunk_pitch=0.05 * np.sin(np.pi * t),
        trunk_pitch_v=0.05 * np.pi * np.cos(np.pi * t),
        left_foot=foot["left"],
        right_foot=foot["right"],
        left_foot_v=foot_v["left"],
        right_foot_v=foot_v["right"],
        left_down=swing is None or swing[0] != "left",
        right_down=swing is None or swing[0] != "right",
    )


def double_support_targets(com) -> PlanarIkTargets:
    """Both feet flat, the left one a 0.25 m stride ahead; trunk upright."""
    return PlanarIkTargets(
        com=np.array(com),
        trunk_pitch=0.0,
        left_foot=np.array([0.25, 0.0, 0.0]),
        right_foot=np.zeros(3),
    )


def forward_kinematics(plant, robot, context, q):
    """CoG [x, z], trunk pitch, and each sole point's [x, z] and foot pitch,
    from Drake's poses (the IK's own Jacobians play no part)."""
    plant.SetPositions(context, q)

    def pitch(body):
        R = plant.EvalBodyPoseInWorld(context, body).rotation().matrix()
        return np.arctan2(-R[0, 2], R[0, 0])

    def sole(foot):
        X_WF: RigidTransform = plant.EvalBodyPoseInWorld(context, foot)
        p_WS = X_WF.multiply([0.0, 0.0, -ANKLE_HEIGHT])
        return np.array([p_WS[0], p_WS[2], pitch(foot)])

    p_WCom = plant.CalcCenterOfMassPositionInWorld(context)
    return np.concatenate(
        [
            p_WCom[::2],
            [pitch(robot.trunk)],
            sole(robot.sole["left"]),
            sole(robot.sole["right"]),
        ]
    )
