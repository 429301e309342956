import time, numpy as np, warp as wp
wp.config.quiet = True
wp.init()
N = 1424; E = 1
@wp.kernel
def k2(a: wp.array2d(dtype=wp.vec3), out: wp.array2d(dtype=wp.vec3)):
    e, i = wp.tid()
    out[e, i] = a[e, i]
@wp.kernel
def k20(a: wp.array2d(dtype=wp.vec3), out: wp.array2d(dtype=wp.vec3),
        a1: wp.array2d(dtype=wp.vec3), a2: wp.array2d(dtype=wp.vec3), a3: wp.array2d(dtype=wp.vec3), a4: wp.array2d(dtype=wp.vec3),
        a5: wp.array2d(dtype=wp.vec3), a6: wp.array2d(dtype=wp.vec3), a7: wp.array2d(dtype=wp.vec3), a8: wp.array2d(dtype=wp.vec3),
        a9: wp.array2d(dtype=wp.vec3), a10: wp.array2d(dtype=wp.vec3), a11: wp.array2d(dtype=wp.vec3), a12: wp.array2d(dtype=wp.vec3),
        a13: wp.array2d(dtype=wp.vec3), a14: wp.array2d(dtype=wp.vec3), a15: wp.array2d(dtype=wp.vec3), a16: wp.array2d(dtype=wp.vec3),
        a17: wp.array2d(dtype=wp.vec3), a18: wp.array2d(dtype=wp.vec3)):
    e, i = wp.tid()
    out[e, i] = a[e, i]
@wp.kernel
def k20use(a: wp.array2d(dtype=wp.vec3), out: wp.array2d(dtype=wp.vec3),
        a1: wp.array2d(dtype=wp.vec3), a2: wp.array2d(dtype=wp.vec3), a3: wp.array2d(dtype=wp.vec3), a4: wp.array2d(dtype=wp.vec3),
        a5: wp.array2d(dtype=wp.vec3), a6: wp.array2d(dtype=wp.vec3), a7: wp.array2d(dtype=wp.vec3), a8: wp.array2d(dtype=wp.vec3),
        a9: wp.array2d(dtype=wp.vec3), a10: wp.array2d(dtype=wp.vec3), a11: wp.array2d(dtype=wp.vec3), a12: wp.array2d(dtype=wp.vec3),
        a13: wp.array2d(dtype=wp.vec3), a14: wp.array2d(dtype=wp.vec3), a15: wp.array2d(dtype=wp.vec3), a16: wp.array2d(dtype=wp.vec3),
        a17: wp.array2d(dtype=wp.vec3), a18: wp.array2d(dtype=wp.vec3)):
    e, i = wp.tid()
    s = a[e, i] + a1[e, i] + a2[e, i] + a3[e, i] + a4[e, i] + a5[e, i] + a6[e, i] + a7[e, i] + a8[e, i]
    out[e, i] = s
    a9[e, i] = s; a10[e, i] = s; a11[e, i] = s; a12[e, i] = s; a13[e, i] = s; a14[e, i] = s; a15[e, i] = s; a16[e, i] = s; a17[e, i] = s
@wp.kernel
def k20use1(a: wp.array(dtype=wp.vec3), out: wp.array(dtype=wp.vec3),
        a1: wp.array(dtype=wp.vec3), a2: wp.array(dtype=wp.vec3), a3: wp.array(dtype=wp.vec3), a4: wp.array(dtype=wp.vec3),
        a5: wp.array(dtype=wp.vec3), a6: wp.array(dtype=wp.vec3), a7: wp.array(dtype=wp.vec3), a8: wp.array(dtype=wp.vec3),
        a9: wp.array(dtype=wp.vec3), a10: wp.array(dtype=wp.vec3), a11: wp.array(dtype=wp.vec3), a12: wp.array(dtype=wp.vec3),
        a13: wp.array(dtype=wp.vec3), a14: wp.array(dtype=wp.vec3), a15: wp.array(dtype=wp.vec3), a16: wp.array(dtype=wp.vec3),
        a17: wp.array(dtype=wp.vec3), a18: wp.array(dtype=wp.vec3)):
    i = wp.tid()
    s = a[i] + a1[i] + a2[i] + a3[i] + a4[i] + a5[i] + a6[i] + a7[i] + a8[i]
    out[i] = s
    a9[i] = s; a10[i] = s; a11[i] = s; a12[i] = s; a13[i] = s; a14[i] = s; a15[i] = s; a16[i] = s; a17[i] = s

@wp.kernel
def k20use2a(n: int, a: wp.array2d(dtype=wp.vec3), out: wp.array2d(dtype=wp.vec3),
        a1: wp.array2d(dtype=wp.vec3), a2: wp.array2d(dtype=wp.vec3), a3: wp.array2d(dtype=wp.vec3), a4: wp.array2d(dtype=wp.vec3),
        a5: wp.array2d(dtype=wp.vec3), a6: wp.array2d(dtype=wp.vec3), a7: wp.array2d(dtype=wp.vec3), a8: wp.array2d(dtype=wp.vec3),
        a9: wp.array2d(dtype=wp.vec3), a10: wp.array2d(dtype=wp.vec3), a11: wp.array2d(dtype=wp.vec3), a12: wp.array2d(dtype=wp.vec3),
        a13: wp.array2d(dtype=wp.vec3), a14: wp.array2d(dtype=wp.vec3), a15: wp.array2d(dtype=wp.vec3), a16: wp.array2d(dtype=wp.vec3),
        a17: wp.array2d(dtype=wp.vec3), a18: wp.array2d(dtype=wp.vec3)):
    t = wp.tid()
    e = t / n
    i = t - e * n
    s = a[e, i] + a1[e, i] + a2[e, i] + a3[e, i] + a4[e, i] + a5[e, i] + a6[e, i] + a7[e, i] + a8[e, i]
    out[e, i] = s
    a9[e, i] = s; a10[e, i] = s; a11[e, i] = s; a12[e, i] = s; a13[e, i] = s; a14[e, i] = s; a15[e, i] = s; a16[e, i] = s; a17[e, i] = s
@wp.kernel
def k20read(a: wp.array2d(dtype=wp.vec3), out: wp.array2d(dtype=wp.vec3),
        a1: wp.array2d(dtype=wp.vec3), a2: wp.array2d(dtype=wp.vec3), a3: wp.array2d(dtype=wp.vec3), a4: wp.array2d(dtype=wp.vec3),
        a5: wp.array2d(dtype=wp.vec3), a6: wp.array2d(dtype=wp.vec3), a7: wp.array2d(dtype=wp.vec3), a8: wp.array2d(dtype=wp.vec3),
        a9: wp.array2d(dtype=wp.vec3), a10: wp.array2d(dtype=wp.vec3), a11: wp.array2d(dtype=wp.vec3), a12: wp.array2d(dtype=wp.vec3),
        a13: wp.array2d(dtype=wp.vec3), a14: wp.array2d(dtype=wp.vec3), a15: wp.array2d(dtype=wp.vec3), a16: wp.array2d(dtype=wp.vec3),
        a17: wp.array2d(dtype=wp.vec3), a18: wp.array2d(dtype=wp.vec3)):
    e, i = wp.tid()
    s = a[e, i] + a1[e, i] + a2[e, i] + a3[e, i] + a4[e, i] + a5[e, i] + a6[e, i] + a7[e, i] + a8[e, i]
    s = s + a9[e, i] + a10[e, i] + a11[e, i] + a12[e, i] + a13[e, i] + a14[e, i] + a15[e, i] + a16[e, i] + a17[e, i]
    out[e, i] = s
arrs = [wp.zeros((E, N), dtype=wp.vec3) for _ in range(20)]
arrs1 = [wp.zeros(N, dtype=wp.vec3) for _ in range(20)]
for name, k, dim, args in [("k2", k2, (E, N), arrs[:2]), ("k20", k20, (E, N), arrs), ("k20use", k20use, (E, N), arrs), ("k20use1d", k20use1, N, arrs1), ("2d arr 1d tid", k20use2a, E * N, [N] + arrs), ("k20read", k20read, (E, N), arrs)]:
    cmd = wp.launch(k, dim, args, record_cmd=True)
    cmd.launch()
    best = 1e9
    for rep in range(5):
        t = time.perf_counter()
        for _ in range(3000):
            cmd.launch()
        best = min(best, (time.perf_counter() - t) / 3000)
    print(f"{name:10s} {best*1e6:7.1f} us/launch {best*1e9/N:6.1f} ns/point")
