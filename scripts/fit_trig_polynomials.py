#!/usr/bin/env python3
"""Fits the polynomials of include/scarasim/trig.hpp by the Remez exchange, in 50 digits.

On |r| <= pi/4, with z = r^2:
    sin r = r + r z S(z),            S of degree 5, minimising the relative error of sin,
    cos r = 1 + z (-1/2 + z C(z)),   C of degree 5, minimising the relative error of cos;
on |t| <= tan(pi/12), with z = t^2:
    atan t = t + t z A(z),           A of degree 8, minimising the relative error of atan.
Prints each coefficient as a C hexadecimal literal and the maximum relative error.
Needs python3-mpmath (a Debian package); it is not a build or run-time dependency.
"""
import mpmath as mp

mp.mp.dps = 50


def remez(f, weight, n, B, grid=4000, iterations=30):
    """Coefficients c_0..c_{n-1} of the polynomial p minimising max |weight (f - p)| on [0, B]."""
    m = n + 1
    nodes = [B / 2 * (1 - mp.cos(mp.pi * (i + 0.5) / m)) for i in range(m)]
    points = [B * k / grid for k in range(grid + 1)]
    for _ in range(iterations):
        # Solve p(x_i) + (-1)^i E / weight(x_i) = f(x_i): equal ripple on the nodes.
        a = mp.matrix(m, m)
        y = mp.matrix(m, 1)
        for i, x in enumerate(nodes):
            for j in range(n):
                a[i, j] = x ** j
            a[i, n] = (-1) ** i / weight(x)
            y[i] = f(x)
        sol = mp.lu_solve(a, y)
        c = [sol[j] for j in range(n)]
        level = abs(sol[n])
        error = [weight(x) * (f(x) - mp.polyval(c[::-1], x)) for x in points]
        # One extremum per run of equal sign, then the m consecutive ones with the largest minimum.
        extrema, run = [], [0]
        for k in range(1, len(points)):
            if mp.sign(error[k]) == mp.sign(error[run[-1]]):
                run.append(k)
            else:
                extrema.append(max(run, key=lambda i: abs(error[i])))
                run = [k]
        extrema.append(max(run, key=lambda i: abs(error[i])))
        worst = max(abs(e) for e in error)
        if len(extrema) < m:
            break
        start = max(range(len(extrema) - m + 1), key=lambda s: min(abs(error[i]) for i in extrema[s:s + m]))
        nodes = [points[i] for i in extrema[start:start + m]]
        if (worst - level) / worst < 1e-6:
            break
    return c, worst


def sin_tail(z):  # S(z) = (sin r - r) / r^3
    r = mp.sqrt(z)
    return mp.mpf(-1) / 6 if z == 0 else (mp.sin(r) - r) / r ** 3


def cos_tail(z):  # C(z) = (cos r - 1 + z/2) / z^2
    r = mp.sqrt(z)
    return mp.mpf(1) / 24 if z == 0 else (mp.cos(r) - 1 + z / 2) / z ** 2


def atan_tail(z):  # A(z) = (atan t - t) / t^3
    t = mp.sqrt(z)
    return mp.mpf(-1) / 3 if z == 0 else (mp.atan(t) - t) / t ** 3


if __name__ == "__main__":
    quarter_pi, twelfth_pi = (mp.pi / 4) ** 2, mp.tan(mp.pi / 12) ** 2
    fits = {
        "s": remez(sin_tail, lambda z: z, 6, quarter_pi),  # sin error r^3 (S - p), relative: z (S - p)
        "c": remez(cos_tail, lambda z: z * z / mp.cos(mp.sqrt(z)), 6, quarter_pi),  # z^2 (C - p) / cos r
        "a": remez(atan_tail, lambda z: z, 9, twelfth_pi),  # atan error t^3 (A - p), relative: z (A - p)
    }
    for name, (coefficients, worst) in fits.items():
        print(f"// relative error {mp.nstr(worst, 3)} (2^{mp.nstr(mp.log(worst, 2), 3)})")
        print(", ".join(f"{name}{i + 1} = {float(c).hex()}" for i, c in enumerate(coefficients)))
