"""Disturbances: pushes on a body of the plant, for push-recovery tests."""

from zmpwalk.systems.disturbance.push import (
    AddPushes,
    Push,
    PushSource,
    push_force_columns,
    push_metrics,
)

__all__ = ["AddPushes", "Push", "PushSource", "push_force_columns", "push_metrics"]
