"""Warp kernels of warp-hand, installed as ``warp_hand.kernels``.

One physical effect per module: ``geometry`` (shape distance functions), ``hand_kinematics``
(forward kinematics of the finger chains), ``contact`` (bone-object contact detection),
``soft`` (the soft muscle layer's point masses on PD springs, over flat (env, point) views),
``sensors`` (the touch sensors), ``object_body`` (free-body integration of the thrown object with
implicit contact), ``hand_dynamics`` (articulated PD integration), ``wrist`` (the kinematic wrist),
``arm`` (kinematic arm forward kinematics), ``reset`` (resets of a subset of envs), ``proactive`` (the proactive
environment's actions, observations, rewards and resets), and the tools ``bench`` (standalone
profiling entry point) and ``traffic`` (bytes moved per substep).
"""
