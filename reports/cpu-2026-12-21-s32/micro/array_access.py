"""Session 32: what a 2-d array access costs in a Warp CPU kernel against a 1-d one (1,424 threads; each reads
9 vec3 and writes 10, or reads 18 and writes one; recorded launches, as HandSim replays them).

    OMP_NUM_THREADS=1 taskset -c 1 python reports/cpu-2026-12-21-s32/micro/array_access.py
"""
import time

import warp as wp

N, E = 1424, 1
A2 = wp.array2d(dtype=wp.vec3)
A1 = wp.array(dtype=wp.vec3)


@wp.kernel
def copy_2d(a: A2, out: A2):
    e, i = wp.tid()
    out[e, i] = a[e, i]


@wp.kernel
def copy_2d_18_unused(a: A2, out: A2, u: A2, v: A2, w: A2, x: A2, y: A2, z: A2, a1: A2, a2: A2, a3: A2,
                      a4: A2, a5: A2, a6: A2, a7: A2, a8: A2, a9: A2, a10: A2, a11: A2, a12: A2):
    e, i = wp.tid()
    out[e, i] = a[e, i]


@wp.kernel
def rw_2d(r0: A2, r1: A2, r2: A2, r3: A2, r4: A2, r5: A2, r6: A2, r7: A2, r8: A2,
          w0: A2, w1: A2, w2: A2, w3: A2, w4: A2, w5: A2, w6: A2, w7: A2, w8: A2, w9: A2):
    e, i = wp.tid()
    s = r0[e, i] + r1[e, i] + r2[e, i] + r3[e, i] + r4[e, i] + r5[e, i] + r6[e, i] + r7[e, i] + r8[e, i]
    w0[e, i] = s
    w1[e, i] = s
    w2[e, i] = s
    w3[e, i] = s
    w4[e, i] = s
    w5[e, i] = s
    w6[e, i] = s
    w7[e, i] = s
    w8[e, i] = s
    w9[e, i] = s


@wp.kernel
def rw_1d(r0: A1, r1: A1, r2: A1, r3: A1, r4: A1, r5: A1, r6: A1, r7: A1, r8: A1,
          w0: A1, w1: A1, w2: A1, w3: A1, w4: A1, w5: A1, w6: A1, w7: A1, w8: A1, w9: A1):
    t = wp.tid()
    s = r0[t] + r1[t] + r2[t] + r3[t] + r4[t] + r5[t] + r6[t] + r7[t] + r8[t]
    w0[t] = s
    w1[t] = s
    w2[t] = s
    w3[t] = s
    w4[t] = s
    w5[t] = s
    w6[t] = s
    w7[t] = s
    w8[t] = s
    w9[t] = s


@wp.kernel
def rw_2d_1d_launch(n: int, r0: A2, r1: A2, r2: A2, r3: A2, r4: A2, r5: A2, r6: A2, r7: A2, r8: A2,
                    w0: A2, w1: A2, w2: A2, w3: A2, w4: A2, w5: A2, w6: A2, w7: A2, w8: A2, w9: A2):
    t = wp.tid()
    e = t / n
    i = t - e * n
    s = r0[e, i] + r1[e, i] + r2[e, i] + r3[e, i] + r4[e, i] + r5[e, i] + r6[e, i] + r7[e, i] + r8[e, i]
    w0[e, i] = s
    w1[e, i] = s
    w2[e, i] = s
    w3[e, i] = s
    w4[e, i] = s
    w5[e, i] = s
    w6[e, i] = s
    w7[e, i] = s
    w8[e, i] = s
    w9[e, i] = s


@wp.kernel
def read18_2d(r0: A2, r1: A2, r2: A2, r3: A2, r4: A2, r5: A2, r6: A2, r7: A2, r8: A2,
              r9: A2, r10: A2, r11: A2, r12: A2, r13: A2, r14: A2, r15: A2, r16: A2, r17: A2, out: A2):
    e, i = wp.tid()
    s = r0[e, i] + r1[e, i] + r2[e, i] + r3[e, i] + r4[e, i] + r5[e, i] + r6[e, i] + r7[e, i] + r8[e, i]
    s = s + r9[e, i] + r10[e, i] + r11[e, i] + r12[e, i] + r13[e, i] + r14[e, i] + r15[e, i] + r16[e, i] + r17[e, i]
    out[e, i] = s


def main():
    wp.config.quiet = True
    a2 = [wp.zeros((E, N), dtype=wp.vec3) for _ in range(20)]
    a1 = [wp.zeros(E * N, dtype=wp.vec3) for _ in range(19)]
    cases = [("copy, 2-d", copy_2d, (E, N), a2[:2]), ("copy, 2-d, 18 unused arrays", copy_2d_18_unused, (E, N), a2),
             ("9 reads 10 writes, 2-d", rw_2d, (E, N), a2[:19]), ("9 reads 10 writes, 1-d", rw_1d, E * N, a1),
             ("the same 2-d, 1-d launch", rw_2d_1d_launch, E * N, [N] + a2[:19]),
             ("18 reads 1 write, 2-d", read18_2d, (E, N), a2[:19])]
    for name, k, dim, args in cases:
        cmd = wp.launch(k, dim, args, record_cmd=True)
        cmd.launch()
        best = 1e9
        for _ in range(5):
            t = time.perf_counter()
            for _ in range(3000):
                cmd.launch()
            best = min(best, (time.perf_counter() - t) / 3000)
        print(f"{name:30s} {best * 1e6:7.1f} us/launch {best * 1e9 / N:6.1f} ns/thread")


if __name__ == "__main__":
    main()
