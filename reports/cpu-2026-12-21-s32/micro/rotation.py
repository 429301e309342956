"""Session 32: a bone's quaternion rotation against a mat33 product, one CPU thread per soft point (1,424).

    OMP_NUM_THREADS=1 taskset -c 1 python reports/cpu-2026-12-21-s32/micro/rotation.py
"""
import time

import numpy as np
import warp as wp

N, E, B = 1424, 1, 23
V3 = wp.array2d(dtype=wp.vec3)


@wp.kernel
def k_copy(b: wp.array(dtype=int), loc: wp.array(dtype=wp.vec3), pos: V3, rot: wp.array2d(dtype=wp.quat), out: V3):
    e, i = wp.tid()
    out[e, i] = loc[i]


@wp.kernel
def k_quat(b: wp.array(dtype=int), loc: wp.array(dtype=wp.vec3), pos: V3, rot: wp.array2d(dtype=wp.quat), out: V3):
    e, i = wp.tid()
    bb = b[i]
    out[e, i] = pos[e, bb] + wp.quat_rotate(rot[e, bb], loc[i])


@wp.kernel
def k_mat(b: wp.array(dtype=int), loc: wp.array(dtype=wp.vec3), pos: V3, rot: wp.array2d(dtype=wp.mat33), out: V3):
    e, i = wp.tid()
    bb = b[i]
    out[e, i] = pos[e, bb] + rot[e, bb] * loc[i]


@wp.kernel
def k_quat4(b: wp.array(dtype=int), loc: wp.array(dtype=wp.vec3), pos: V3, rot: wp.array2d(dtype=wp.quat), out: V3):
    e, i = wp.tid()
    bb = b[i]
    q = rot[e, bb]
    x = loc[i]
    for _ in range(4):
        x = wp.quat_rotate(q, x)
    out[e, i] = pos[e, bb] + x


def main():
    wp.config.quiet = True
    rng = np.random.default_rng(0)
    b = wp.array(rng.integers(0, B, N).astype(np.int32), dtype=int)
    loc = wp.array(rng.normal(size=(N, 3)).astype(np.float32), dtype=wp.vec3)
    pos = wp.array(rng.normal(size=(E, B, 3)).astype(np.float32), dtype=wp.vec3)
    q = rng.normal(size=(E, B, 4))
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    rot = wp.array(q.astype(np.float32), dtype=wp.quat)
    mat = wp.array(np.tile(np.eye(3, dtype=np.float32), (E, B, 1, 1)), dtype=wp.mat33)
    out = wp.zeros((E, N), dtype=wp.vec3)
    for name, k, r in [("copy", k_copy, rot), ("quat", k_quat, rot), ("mat", k_mat, mat), ("quat x4", k_quat4, rot)]:
        wp.launch(k, (E, N), [b, loc, pos, r, out])
        best = 1e9
        for _ in range(5):
            t = time.perf_counter()
            for _ in range(2000):
                wp.launch(k, (E, N), [b, loc, pos, r, out])
            best = min(best, (time.perf_counter() - t) / 2000)
        print(f"{name:8s} {best * 1e6:7.1f} us/launch {best * 1e9 / N:6.1f} ns/thread")


if __name__ == "__main__":
    main()
