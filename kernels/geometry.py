"""Shape distance functions and small linear algebra shared by the kernels.

Object shapes (ids as in assets/objects.json): 0 sphere (size.x = radius), 1 cube and
3 prism (size = half extents), 2 capsule (size.x = radius, size.y = half length along local y).
All distances in metres.
"""
import warp as wp

SPHERE = wp.constant(0)
CUBE = wp.constant(1)
CAPSULE = wp.constant(2)
PRISM = wp.constant(3)

mat66 = wp.types.matrix(shape=(6, 6), dtype=wp.float32)
vec6 = wp.types.vector(length=6, dtype=wp.float32)
mat63 = wp.types.matrix(shape=(6, 3), dtype=wp.float32)

GOLDEN_ITERS = wp.constant(24)


@wp.func
def shape_sdf(shape: int, size: wp.vec3, p: wp.vec3):
    """Signed distance [m] of local point p to the shape surface (negative inside)."""
    if shape == SPHERE:
        return wp.length(p) - size[0]
    if shape == CAPSULE:
        c = wp.vec3(0.0, wp.clamp(p[1], -size[1], size[1]), 0.0)
        return wp.length(p - c) - size[0]
    q = wp.vec3(wp.abs(p[0]) - size[0], wp.abs(p[1]) - size[1], wp.abs(p[2]) - size[2])
    outside = wp.length(wp.vec3(wp.max(q[0], 0.0), wp.max(q[1], 0.0), wp.max(q[2], 0.0)))
    inside = wp.min(wp.max(q[0], wp.max(q[1], q[2])), 0.0)
    return outside + inside


@wp.func
def shape_bound(shape: int, size: wp.vec3):
    """Radius [m] of a sphere about the shape's centre that holds the whole shape."""
    if shape == SPHERE:
        return size[0]
    if shape == CAPSULE:
        return size[0] + size[1]
    return wp.length(size)


@wp.func
def shape_sdf_grad(shape: int, size: wp.vec3, p: wp.vec3):
    """Outward unit normal (gradient of shape_sdf) at local point p."""
    if shape == SPHERE:
        return wp.normalize(p)
    if shape == CAPSULE:
        c = wp.vec3(0.0, wp.clamp(p[1], -size[1], size[1]), 0.0)
        return wp.normalize(p - c)
    q = wp.vec3(wp.abs(p[0]) - size[0], wp.abs(p[1]) - size[1], wp.abs(p[2]) - size[2])
    s = wp.vec3(wp.sign(p[0]), wp.sign(p[1]), wp.sign(p[2]))
    if q[0] > 0.0 or q[1] > 0.0 or q[2] > 0.0:
        o = wp.vec3(wp.max(q[0], 0.0) * s[0], wp.max(q[1], 0.0) * s[1], wp.max(q[2], 0.0) * s[2])
        return wp.normalize(o)
    if q[0] >= q[1] and q[0] >= q[2]:
        return wp.vec3(s[0], 0.0, 0.0)
    if q[1] >= q[2]:
        return wp.vec3(0.0, s[1], 0.0)
    return wp.vec3(0.0, 0.0, s[2])


@wp.func
def segment_closest_t(shape: int, size: wp.vec3, a: wp.vec3, b: wp.vec3):
    """Parameter t in [0, 1] of the point a + t (b - a) nearest the shape.

    The signed distance of a convex shape is convex along a segment, so a golden-section
    search converges to the minimum (0.618^24 ~ 1e-5 of the segment length).
    """
    lo = float(0.0)
    hi = float(1.0)
    g = float(0.6180339887)
    x1 = hi - g * (hi - lo)
    x2 = lo + g * (hi - lo)
    f1 = shape_sdf(shape, size, a + (b - a) * x1)
    f2 = shape_sdf(shape, size, a + (b - a) * x2)
    for _ in range(GOLDEN_ITERS):
        if f1 < f2:
            hi = x2
            x2 = x1
            f2 = f1
            x1 = hi - g * (hi - lo)
            f1 = shape_sdf(shape, size, a + (b - a) * x1)
        else:
            lo = x1
            x1 = x2
            f1 = f2
            x2 = lo + g * (hi - lo)
            f2 = shape_sdf(shape, size, a + (b - a) * x2)
    t = 0.5 * (lo + hi)
    # the ends are candidates too (the search brackets an interior minimum)
    ft = shape_sdf(shape, size, a + (b - a) * t)
    f0 = shape_sdf(shape, size, a)
    fb = shape_sdf(shape, size, b)
    if f0 < ft and f0 <= fb:
        t = 0.0
    elif fb < ft:
        t = 1.0
    return t


@wp.func
def skew(r: wp.vec3):
    return wp.mat33(0.0, -r[2], r[1], r[2], 0.0, -r[0], -r[1], r[0], 0.0)


@wp.func
def add_block(m: mat66, i0: int, j0: int, b: wp.mat33):
    for i in range(3):
        for j in range(3):
            m[i0 + i, j0 + j] = m[i0 + i, j0 + j] + b[i, j]
    return m


@wp.func
def cholesky_solve(A: mat66, b: vec6, n: int):
    """Solve A x = b for the leading n x n block of a symmetric positive definite A."""
    L = mat66()
    for j in range(n):
        s = A[j, j]
        for k in range(j):
            s -= L[j, k] * L[j, k]
        d = wp.sqrt(wp.max(s, 1.0e-20))
        L[j, j] = d
        for i in range(j + 1, n):
            t = A[i, j]
            for k in range(j):
                t -= L[i, k] * L[j, k]
            L[i, j] = t / d
    y = vec6()
    for i in range(n):
        t = b[i]
        for k in range(i):
            t -= L[i, k] * y[k]
        y[i] = t / L[i, i]
    x = vec6()
    for ii in range(n):
        i = n - 1 - ii
        t = y[i]
        for k in range(i + 1, n):
            t -= L[k, i] * x[k]
        x[i] = t / L[i, i]
    return x


@wp.func
def quat_integrate(q: wp.quat, omega: wp.vec3, h: float):
    """Rotate q by the world angular velocity omega [rad/s] over h seconds (exact for constant omega)."""
    ang = wp.length(omega) * h
    if ang < 1.0e-12:
        return q
    dq = wp.quat_from_axis_angle(omega / wp.length(omega), ang)
    return wp.normalize(dq * q)


@wp.func
def world_inertia(rot: wp.quat, diag: wp.vec3):
    R = wp.quat_to_matrix(rot)
    return R * wp.diag(diag) * wp.transpose(R)
