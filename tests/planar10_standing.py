"""planar10 standing on the ground, its implicit PD servos holding a posture:
the rig shared by test_planar10 and test_planar10_contact."""

from pydrake.systems.analysis import Simulator
from pydrake.systems.primitives import ConstantVectorSource

from zmpwalk.models.planar10 import MakePlanar10Plant, SetPlanar10Posture


def standing_simulator(posture):
    """A Simulator of planar10 (Table II torque gains) holding ``posture``
    (Planar10Posture), started there at rest. Returns (simulator, plant,
    robot, plant context)."""
    builder, plant, _, robot = MakePlanar10Plant()
    source = builder.AddSystem(ConstantVectorSource(posture.desired_state()))
    builder.Connect(
        source.get_output_port(),
        plant.get_desired_state_input_port(robot.model_instance),
    )
    simulator = Simulator(builder.Build())
    context = plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    SetPlanar10Posture(plant, context, robot, posture)
    return simulator, plant, robot, context
