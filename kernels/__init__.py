"""Warp kernels of warp-hand, installed as ``warp_hand.kernels``.

One physical effect per module: ``geometry`` (shape distance functions), ``hand_kinematics``
(forward kinematics of the finger chains), ``contact`` (bone-object contact detection),
``object_body`` (free-body integration of the thrown object with implicit contact),
``hand_dynamics`` (articulated PD integration), ``wrist`` (the kinematic wrist), ``arm``
(kinematic arm forward kinematics) and ``bench`` (standalone profiling entry point).
"""
