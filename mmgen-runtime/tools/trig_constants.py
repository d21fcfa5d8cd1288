"""The constants of mmgen-runtime's sine/cosine kernel (src/trig.rs), derived here with mpmath.

    python3 mmgen-runtime/tools/trig_constants.py

1. pi/2 split for Cody-Waite range reduction: P1, P2, P3 of 30 significant bits each (so k*Pj
   is exact for |k| < 2**23) and P4, the rest rounded to a double (the four-part reduction);
   P1T, pi/2 - P1 rounded to a double (the two-part one).
2. Minimax polynomials (Remez exchange, absolute error) on z = r**2 in [0, ZMAX],
   ZMAX = (pi/4 + 1e-9)**2 (the magic-number rounding can leave |r| a hair above pi/4):
     sin r = r + r**3 * S(z),   S(z) ~ (sin(sqrt z) - sqrt z) / z**1.5,   degree 5 in z;
     cos r = 1 - z/2 + z**2 * C(z),   C(z) ~ (cos(sqrt z) - 1 + z/2) / z**2,   degree 5 in z.
   The coefficients are printed as Rust literals that round-trip; the script also prints the
   polynomials' error before rounding, in units of 2**-53.
"""
import mpmath as mp

mp.mp.dps = 80


def split30(x):
    """x rounded to 30 significant bits."""
    m, e = mp.frexp(x)  # x = m * 2**e, 0.5 <= |m| < 1
    return mp.ldexp(mp.nint(mp.ldexp(m, 30)), e - 30)


def lit(x):
    return repr(float(x))


half_pi = mp.pi / 2
p1 = split30(half_pi)
p2 = split30(half_pi - p1)
p3 = split30(half_pi - p1 - p2)
p4 = mp.mpf(float(half_pi - p1 - p2 - p3))
print("// pi/2 = P1 + P2 + P3 + P4, P1..P3 of 30 bits each")
for name, v in [("P1", p1), ("P2", p2), ("P3", p3), ("P4", p4)]:
    assert mp.mpf(float(v)) == v
    print(f"const {name}: f64 = {lit(v)};")
print(f"// |pi/2 - (P1 + P2 + P3 + P4)| = 2**{float(mp.log(abs(half_pi - p1 - p2 - p3 - p4), 2)):.1f}")
p1t = mp.mpf(float(half_pi - p1))
print(f"const P1T: f64 = {lit(p1t)};")
print(f"// |pi/2 - (P1 + P1T)| = 2**{float(mp.log(abs(half_pi - p1 - p1t), 2)):.1f}")
print(f"const TWO_OVER_PI: f64 = {lit(2 / mp.pi)};")

ZMAX = (mp.pi / 4 + mp.mpf("1e-9")) ** 2


def s_of(z):
    if z == 0:
        return mp.mpf(-1) / 6
    r = mp.sqrt(z)
    return (mp.sin(r) - r) / (z * r)


def c_of(z):
    if z == 0:
        return mp.mpf(1) / 24
    return (mp.cos(mp.sqrt(z)) - 1 + z / 2) / (z * z)


def remez(f, degree, a, b, rounds=30):
    """Coefficients c0..c_degree of the minimax polynomial of f on [a, b], and its error."""
    n = degree + 2
    # Chebyshev extrema as the first reference.
    xs = [(a + b) / 2 - (b - a) / 2 * mp.cos(mp.pi * i / (n - 1)) for i in range(n)]
    for _ in range(rounds):
        # Solve sum c_j x_i^j + (-1)^i E = f(x_i).
        A = mp.matrix(n, n)
        y = mp.matrix(n, 1)
        for i, x in enumerate(xs):
            for j in range(degree + 1):
                A[i, j] = x**j
            A[i, degree + 1] = (-1) ** i
            y[i] = f(x)
        sol = mp.lu_solve(A, y)
        coef = [sol[j] for j in range(degree + 1)]
        err = lambda x: mp.polyval(coef[::-1], x) - f(x)
        # New reference: the extrema of the error between sign changes, on a fine grid.
        grid = [a + (b - a) * i / 4000 for i in range(4001)]
        vals = [err(x) for x in grid]
        # Split into runs of equal sign; take each run's extremum.
        runs, cur = [], [0]
        for i in range(1, len(grid)):
            if (vals[i] >= 0) == (vals[cur[-1]] >= 0):
                cur.append(i)
            else:
                runs.append(cur)
                cur = [i]
        runs.append(cur)
        peaks = [max(run, key=lambda i: abs(vals[i])) for run in runs]
        if len(peaks) < n:
            break
        # Keep n alternating peaks with the largest errors.
        while len(peaks) > n:
            if abs(vals[peaks[0]]) < abs(vals[peaks[-1]]):
                peaks.pop(0)
            else:
                peaks.pop()
        xs = [grid[i] for i in peaks]
    worst = max(abs(v) for v in vals)
    return coef, worst


for name, f, first_power in [("S", s_of, 3), ("C", c_of, 4)]:
    coef, worst = remez(f, 5, mp.mpf(0), ZMAX)
    # Error of the term r**p * poly(z) relative to the result (~ r at worst for sin, 1/sqrt 2 for cos).
    scale = ZMAX ** ((first_power - 1) / 2) if name == "S" else ZMAX**2 / mp.cos(mp.pi / 4)
    print(f"// {name}: max |poly - f| = {float(worst):.3e}; the term's error at |r| = pi/4, "
          f"relative to the result: {float(worst * scale / mp.mpf(2)**-53):.2e} x 2**-53")
    for j, c in enumerate(coef):
        print(f"const {name}{j}: f64 = {lit(c)};")
