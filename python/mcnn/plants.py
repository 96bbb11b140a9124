"""Simulated plants: every registered type (pendulum, two_link_arm, joint_chain, mujoco) as a Plant."""
from ._mcnn.plants import Plant, plant_types

__all__ = ["Plant", "plant_types", "Pendulum", "TwoLinkArm", "JointChain", "MujocoPlant"]


def Pendulum(**settings) -> Plant:
    """A damped pendulum: Plant({"type": "pendulum", **settings}) (keys: README, plant sections)."""
    return Plant({"type": "pendulum", **settings})


def TwoLinkArm(**settings) -> Plant:
    """The planar 2-link arm: Plant({"type": "two_link_arm", **settings})."""
    return Plant({"type": "two_link_arm", **settings})


def JointChain(**settings) -> Plant:
    """A chain of coupled joints: Plant({"type": "joint_chain", **settings})."""
    return Plant({"type": "joint_chain", **settings})


def MujocoPlant(model, **settings) -> Plant:
    """A MuJoCo model (MJCF path, relative to the working directory): Plant({"type": "mujoco", "model": model, ...})."""
    import os
    return Plant({"type": "mujoco", "model": os.fspath(model), **settings})
