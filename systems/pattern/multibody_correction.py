"""A CoM pattern the multibody robot can follow: Kajita's two-stage idea.

Every generator here plans for the cart-table model, a point mass at the CoM
height. The multibody robot that moves its CoM along that pattern (and its
feet along the swing trajectories) needs another ZMP, ``multibody_zmp``: the
legs' angular momentum alone moves it by centimetres. Kajita et al.
("Biped walking pattern generation by using preview control of zero-moment
point", ICRA 2003) feed the ZMP error of the multibody model back through the
preview controller as a second stage; any linear generator G serves as the
stage. With u the reference, z(c) the multibody ZMP of the pattern c, the
iteration

    c_0 = G(u),     c_{k+1} = c_k + G(u - z(c_k))

is the same as feeding the generator the modified reference
u_{k+1} = u_k + (u - z(c_k)), because G is linear; ``generator_zmp`` is that
modified reference, which an online generator can consume as it stands.
A pattern that no linear generator made (Shibuya's closed-form LIPM/LPM plan
of planar10's waist) is corrected the same way from c_0 = its own samples b:
c_k = b + G(u_k - u). It
converges because a correction of the CoM changes the multibody ZMP nearly as
it changes the cart-table ZMP (the legs' share is the contraction factor): on
kaynov-ten-steps the walking-window RMS error falls from 22 mm to 2.5, 0.34
and 0.17 mm in three passes. On planar10, whose waist carries the pattern
and moves about half the robot's mass, each pass leaves about a third of the
error (``planar_pattern``).
"""

import dataclasses
from collections.abc import Callable

import numpy as np

from zmpwalk.systems.kinematics.whole_body_motion import WholeBodyMotion
from zmpwalk.systems.pattern.com_pattern import ComPattern
from zmpwalk.systems.pattern.multibody_zmp import CalcGroundWrench, GroundWrench


@dataclasses.dataclass
class MultibodyPattern:
    """A pattern corrected for the multibody model.

    Args:
        pattern: the corrected CoM pattern; its ``zmp_ref`` is the reference.
        generator_zmp: the modified reference (M, axes) the generator was fed
            (m); with a base pattern, the generator's input is its
            difference from the reference.
        motion: the whole-body motion of the corrected pattern.
        wrench: the ground wrench that motion needs.
        zmp_multibody: its ZMP (M, axes) (m).
        rms_error_history: walking-window RMS of |z - u| (m) before each
            correction, then of the result.
    """

    pattern: ComPattern
    generator_zmp: np.ndarray
    motion: WholeBodyMotion
    wrench: GroundWrench
    zmp_multibody: np.ndarray
    rms_error_history: list

    @property
    def rms_error(self) -> float:
        """m, walking-window RMS of the multibody ZMP minus the reference."""
        return self.rms_error_history[-1]

    @property
    def uncorrected_rms_error(self) -> float:
        """m, the same for the pattern before any correction (the
        generator's, or the base)."""
        return self.rms_error_history[0]


def CorrectForMultibody(
    t,
    zmp_ref,
    generate: Callable[[np.ndarray, np.ndarray], ComPattern],
    solve_motion: Callable[[ComPattern], WholeBodyMotion],
    plant,
    window,
    corrections: int = 3,
    tolerance: float = 2e-4,
    base: ComPattern | None = None,
    axes: int = 2,
    ground_wrench: Callable[[WholeBodyMotion], GroundWrench] | None = None,
) -> MultibodyPattern:
    """Iterates the two-stage correction (module docstring).

    Args:
        t: sample times (s), shape (M,).
        zmp_ref: the reference ZMP samples (M, axes) (m).
        generate: a linear generator, ``generate(t, u) -> ComPattern``
            (``generators.sampled_generator``).
        solve_motion: the nominal robot's whole-body motion of a pattern
            (whole-body IK with the feet).
        plant: the nominal plant ``solve_motion`` moves.
        window: boolean mask (M,) of the samples the RMS is taken over (the
            walking window).
        corrections: at most this many correction passes.
        tolerance: m, stop once the walking-window RMS error is below this.
        base: the pattern to correct, b (its zmp_ref is ignored); None for
            the generator's own pattern G(u).
        axes: the ZMP axes followed, the first ``axes`` of [x, y]: 2, or 1
            for a sagittal robot (x; zmp_ref and the patterns (M, 1)).
        ground_wrench: the ground wrench of a motion of ``plant`` (e.g. a
            vectorised one); ``CalcGroundWrench`` if None.
    """
    zmp_ref = np.asarray(zmp_ref, dtype=float)
    if ground_wrench is None:
        context = plant.CreateDefaultContext()

        def ground_wrench(motion):
            return CalcGroundWrench(plant, context, motion)

    generator_zmp = zmp_ref.copy()
    history = []
    for correction in range(corrections + 1):
        if base is None:
            pattern = generate(t, generator_zmp)
        else:
            pattern = _added(base, generate(t, generator_zmp - zmp_ref))
        motion = solve_motion(pattern)
        wrench = ground_wrench(motion)
        zmp = wrench.zmp()[:, :axes]
        error = zmp_ref - zmp
        history.append(float(np.sqrt(np.mean(np.sum(error[window] ** 2, axis=1)))))
        if history[-1] < tolerance or correction == corrections:
            break
        generator_zmp = generator_zmp + error
    pattern = dataclasses.replace(pattern, zmp_ref=zmp_ref)
    return MultibodyPattern(pattern, generator_zmp, motion, wrench, zmp, history)


def _added(base: ComPattern, correction: ComPattern) -> ComPattern:
    """``base`` moved by the generator's ``correction`` pattern."""
    return ComPattern(
        base.t,
        correction.zmp_ref,
        base.com + correction.com,
        base.com_v + correction.com_v,
        base.com_a + correction.com_a,
    )
