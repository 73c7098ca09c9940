#!/usr/bin/env python3
"""Symbolic derivation of the kneed passive walker (thesis 6.1, Appendix A; Chen 2007).

Usage:
    python3 tools/kneed_walker.py            # derive, check the closed forms, list the
                                             # appendix typos, print the Rust reference table
    python3 tools/kneed_walker.py --table    # print only the Rust reference table
    python3 tools/kneed_walker.py --write-tests
                                             # replace the table in tests/kneed_walker.rs

Needs sympy (`pip install sympy`).

Model (thesis fig. 6.2, Chen 2007 fig. 3-1): point masses only. Angles are measured from
the vertical (gravity), counter-clockwise positive, the walker walks towards +x (down a
slope that descends towards +x):

    stance leg (straight, length L = l_s + l_t), from the stance foot F = 0 upwards along
        e(q1) = (-sin q1, cos q1):  shank mass m_s at a1, thigh mass m_t at l_s + a2,
        hip mass m_h at L
    swing thigh from the hip H downwards along d(q2) = (sin q2, -cos q2): thigh mass m_t at
        b2, knee K at l_t = a2 + b2
    swing shank from the knee along d(q3): shank mass m_s at b1, foot at l_s = a1 + b1

so a1 is foot -> shank mass, b1 shank mass -> knee, a2 knee -> thigh mass, b2 thigh mass ->
hip, on either leg (the appendix's N and M11 fix this reading).

The legs may differ in mass (thesis 6.2.2, the unbalanced ratio alpha_b): the stance leg
carries (m_t1, m_s1), the swing leg (m_t2, m_s2); the heel strike's post-impact side has
them swapped (the old swing leg stands). EQUAL = {m_t1: m_t, m_t2: m_t, ...} gives the
balanced walker, whose forms are checked against Appendix A.

What the script does:
  1. Lagrange: M(q), the Coriolis/centrifugal vector h(q, qd) = C(q, qd) qd and N(q) = dV/dq,
     for the knee-free (3 DOF) and knee-locked (2 DOF, q3 = q2) phases, and checks them
     against the closed forms the Rust model uses (crates/moit-core/src/models/kneed_walker.rs).
  2. The strikes from angular momentum computed directly as sum m (r - P) x v:
       knee strike: whole system about the stance foot, swing leg about the hip;
       heel strike: whole system about the new stance foot (the swing foot), the old stance
       leg (the new swing leg) about the hip; the new swing leg is rigid through the
       collision (qd3+ = qd2+, Chen 2007 sec. 3.2.2).
  3. Compares every printed Appendix A entry with the derivation at random states and
     lists the entries that differ (the typos).
  4. Prints reference values at random states as Rust tables for tests/kneed_walker.rs:
     REFERENCE (equal legs) and REFERENCE_UNBALANCED (alpha_b in [0.5, 2], either leg in
     stance: left leg factor 2 alpha_b / (1 + alpha_b), right 2 / (1 + alpha_b)).
"""

import random
import sys

import sympy as sp

q1, q2, q3 = sp.symbols("q1 q2 q3", real=True)
d1, d2, d3 = sp.symbols("qd1 qd2 qd3", real=True)
m_h, m_t, m_s, a1, b1, a2, b2, g = sp.symbols("m_h m_t m_s a1 b1 a2 b2 g", positive=True)
# The legs may differ (thesis 6.2.2, the unbalanced ratio alpha_b): the stance leg carries
# thigh and shank masses (m_t1, m_s1), the swing leg (m_t2, m_s2). EQUAL makes them the
# legs of the balanced walker.
m_t1, m_s1, m_t2, m_s2 = sp.symbols("m_t1 m_s1 m_t2 m_s2", positive=True)
EQUAL = {m_t1: m_t, m_t2: m_t, m_s1: m_s, m_s2: m_s}
l_s = a1 + b1
l_t = a2 + b2
L = l_s + l_t
Q = sp.Matrix([q1, q2, q3])
QD = sp.Matrix([d1, d2, d3])


def e(th):
    """Unit vector at angle th from the vertical, pointing up (foot -> hip)."""
    return sp.Matrix([-sp.sin(th), sp.cos(th)])


def d(th):
    """Unit vector at angle th from the vertical, pointing down (hip -> foot)."""
    return -e(th)


def cross(a, b):
    return a[0] * b[1] - a[1] * b[0]


def vel(r, coords=Q, rates=QD):
    return r.jacobian(coords) * rates


# ---- geometry (stance foot at the origin) --------------------------------------------
hip = L * e(q1)
knee = hip + l_t * d(q2)
foot = knee + l_s * d(q3)
masses = [  # (mass, position, leg)
    (m_s1, a1 * e(q1), "stance"),
    (m_t1, (l_s + a2) * e(q1), "stance"),
    (m_h, hip, "hip"),
    (m_t2, hip + b2 * d(q2), "swing"),
    (m_s2, knee + b1 * d(q3), "swing"),
]

T = sum(m * (vel(r).T * vel(r))[0] for m, r, _ in masses) / 2
V = sum(m * g * r[1] for m, r, _ in masses)


def lagrange(T, V, coords, rates):
    n = len(coords)
    M = sp.zeros(n, n)
    for i in range(n):
        for j in range(n):
            M[i, j] = sp.simplify(sp.diff(T, rates[i], rates[j]))
    p = sp.Matrix([sp.diff(T, r) for r in rates])
    # h = (dp/dq) qd - dT/dq  (the part of d/dt dT/dqd - dT/dq without qdd)
    h = p.jacobian(coords) * sp.Matrix(rates) - sp.Matrix([sp.diff(T, c) for c in coords])
    h = sp.simplify(h)
    N = sp.simplify(sp.Matrix([sp.diff(V, c) for c in coords]))
    return M, h, N


M, h, N = lagrange(T, V, list(Q), list(QD))

# knee-locked phase: q3 = q2 as a constraint of the Lagrangian
lock = {q3: q2, d3: d2}
TL = T.subs(lock)
VL = V.subs(lock)
ML, hL, NL = lagrange(TL, VL, [q1, q2], [d1, d2])

# ---- the closed forms used in Rust ----------------------------------------------------
# Stance leg (m_t1, m_s1), swing leg (m_t2, m_s2); with EQUAL they are the module docs'
# balanced-walker forms.
k12 = -(m_t2 * b2 + m_s2 * l_t) * L
k13 = -m_s2 * b1 * L
k23 = m_s2 * l_t * b1
M11 = m_s1 * a1**2 + m_t1 * (l_s + a2) ** 2 + (m_h + m_t2 + m_s2) * L**2
M22 = m_t2 * b2**2 + m_s2 * l_t**2
M33 = m_s2 * b1**2
s = lambda i, j: sp.sin([q1, q2, q3][i] - [q1, q2, q3][j])  # noqa: E731
c = lambda i, j: sp.cos([q1, q2, q3][i] - [q1, q2, q3][j])  # noqa: E731
M_rust = sp.Matrix(
    [
        [M11, k12 * c(0, 1), k13 * c(0, 2)],
        [k12 * c(0, 1), M22, k23 * c(1, 2)],
        [k13 * c(0, 2), k23 * c(1, 2), M33],
    ]
)
h_rust = sp.Matrix(
    [
        k12 * s(0, 1) * d2**2 + k13 * s(0, 2) * d3**2,
        -k12 * s(0, 1) * d1**2 + k23 * s(1, 2) * d3**2,
        -k13 * s(0, 2) * d1**2 - k23 * s(1, 2) * d2**2,
    ]
)
g1 = m_s1 * a1 + m_t1 * (l_s + a2) + (m_h + m_t2 + m_s2) * L
g2 = m_t2 * b2 + m_s2 * l_t
g3 = m_s2 * b1
N_rust = sp.Matrix([-g1 * g * sp.sin(q1), g2 * g * sp.sin(q2), g3 * g * sp.sin(q3)])
V_rust = g * (g1 * sp.cos(q1) - g2 * sp.cos(q2) - g3 * sp.cos(q3))
S = sp.Matrix([[1, 0], [0, 1], [0, 1]])  # qd = S qd_r in the locked phase


def is_zero(expr):
    return sp.simplify(sp.expand_trig(sp.expand(expr))) == 0


def check_closed_forms():
    ok = True
    for name, a, b in [
        ("M", M, M_rust),
        ("h", h, h_rust),
        ("N", N, N_rust),
        ("V", sp.Matrix([V]), sp.Matrix([V_rust])),
        # the locked phase is the projection of the free one onto qd3 = qd2
        ("M_locked = S^T M S", ML, (S.T * M_rust * S).subs(lock)),
        ("h_locked = S^T h", hL, (S.T * h_rust).subs(lock)),
        ("N_locked = S^T N", NL, (S.T * N_rust).subs(lock)),
    ]:
        good = all(is_zero(x) for x in (a - b))
        ok &= good
        print(f"  {name:22s} {'ok' if good else 'DIFFERS'}")
    return ok


# ---- strikes from angular momentum ----------------------------------------------------
def ang_mom(point, items, coords=Q, rates=QD):
    """z-angular momentum about `point` of point masses [(m, r)] (r functions of coords)."""
    return sp.expand(sum(m * cross(r - point, vel(r, coords, rates)) for m, r in items))


def coeffs(expr, rates):
    return [sp.simplify(sp.diff(expr, r)) for r in rates]


# knee strike: before = knee free (3 rates), after = locked (qd3 = qd2)
swing_items = [(m, r) for m, r, leg in masses if leg == "swing"]
all_items = [(m, r) for m, r, _ in masses]
H_foot = ang_mom(sp.zeros(2, 1), all_items)
H_hip = ang_mom(hip, swing_items)
Jk_minus = sp.Matrix([coeffs(H_foot, QD), coeffs(H_hip, QD)])
Jk_plus = sp.Matrix(
    [coeffs(H_foot.subs(lock), [d1, d2]), coeffs(H_hip.subs(lock), [d1, d2])]
).subs(q3, q2)

# heel strike: before, knee locked (q3 = q2, qd3 = qd2). The new stance foot is the swing
# foot. After: new coordinates Q1 = q2 (new stance = old swing leg), Q2 = Q3 = q1.
P = foot.subs(lock)
pre_all = [(m, r.subs(q3, q2)) for m, r in all_items]
stance_items = [(m, r) for m, r, leg in masses if leg == "stance"]
H_S_pre = ang_mom(P, [(m, r) for m, r in pre_all], Q, QD).subs(d3, d2)
H_hipst_pre = ang_mom(hip, stance_items)
Jh_minus = sp.Matrix([coeffs(H_S_pre, [d1, d2]), coeffs(H_hipst_pre, [d1, d2])])
# after the strike, in new coordinates (U1, U2), with the new stance foot at P
U1, U2 = sp.symbols("U1 U2", real=True)
E1, E2 = sp.symbols("E1 E2", real=True)  # their rates
new_hip = P + L * e(U1)
# the legs swap: the old swing leg (m_t2, m_s2) stands, the old stance leg (m_t1, m_s1) swings
new_items_stance = [(m_s2, P + a1 * e(U1)), (m_t2, P + (l_s + a2) * e(U1))]
new_items_swing = [(m_t1, new_hip + b2 * d(U2)), (m_s1, new_hip + (l_t + b1) * d(U2))]
new_all = new_items_stance + [(m_h, new_hip)] + new_items_swing
UC = sp.Matrix([U1, U2])
UR = sp.Matrix([E1, E2])
# P depends on (q1, q2) but is fixed during the collision: take it as a constant point
Pc = sp.Matrix(sp.symbols("Px Py", real=True))
new_all_c = [(m, r.subs({P[0]: Pc[0], P[1]: Pc[1]}, simultaneous=True)) for m, r in new_all]


def ang_mom_new(point, items):
    return sp.expand(sum(m * cross(r - point, vel(r, UC, UR)) for m, r in items))


def replace_P(items):
    return [(m, r - P + Pc) for m, r in items]


new_hip_c = new_hip - P + Pc
H_S_post = ang_mom_new(Pc, replace_P(new_all))
H_hipsw_post = ang_mom_new(new_hip_c, replace_P(new_items_swing))
Jh_plus = sp.Matrix([coeffs(H_S_post, [E1, E2]), coeffs(H_hipsw_post, [E1, E2])])
Jh_plus = sp.simplify(Jh_plus.subs({U1: q2, U2: q1}))


def check_strike_forms():
    ok = True
    # knee strike: H_foot = p1 + p2 + p3, H_hip = p2 + p3 (absolute angles)
    sums = sp.Matrix([[1, 1, 1], [0, 1, 1]])
    good = all(is_zero(x) for x in (Jk_minus - sums * M_rust))
    good &= all(is_zero(x) for x in (Jk_plus - (sp.Matrix([[1, 1], [0, 1]]) * (S.T * M_rust * S)).subs(q3, q2)))
    print(f"  {'knee strike = (p1+p2+p3, p2+p3)':34s} {'ok' if good else 'DIFFERS'}")
    ok &= good
    # heel strike closed forms used in Rust: a1_ (a2_) is the old stance (swing) leg's
    # moment about the hip, the legs swap so J+ is the knee-locked M with the legs exchanged
    alpha1 = -m_s1 * a1 * (l_t + b1) - m_t1 * b2 * (l_s + a2)
    alpha2 = -m_s2 * a1 * (l_t + b1) - m_t2 * b2 * (l_s + a2)
    cc = sp.cos(q1 - q2)
    jm = sp.Matrix(
        [
            [alpha1 + (m_h * L + (m_t1 + m_t2) * (l_s + a2) + (m_s1 + m_s2) * a1) * L * cc, alpha2],
            [alpha1, 0],
        ]
    )
    ml11 = m_s2 * a1**2 + m_t2 * (l_s + a2) ** 2 + (m_h + m_t1 + m_s1) * L**2
    ml12 = -(m_t1 * b2 + m_s1 * (l_t + b1)) * L * cc
    ml22 = m_t1 * b2**2 + m_s1 * (l_t + b1) ** 2
    jp = sp.Matrix([[ml11 + ml12, ml12 + ml22], [ml12, ml22]])
    g1_ = all(is_zero(x) for x in (Jh_minus - jm))
    g2_ = all(is_zero(x) for x in (Jh_plus - jp))
    print(f"  {'heel strike J- (closed form)':34s} {'ok' if g1_ else 'DIFFERS'}")
    print(f"  {'heel strike J+ (closed form)':34s} {'ok' if g2_ else 'DIFFERS'}")
    return ok and g1_ and g2_


# ---- Appendix A as printed (same legs: st = sw) ---------------------------------------
def appendix():
    cc = lambda x, y: sp.cos(x - y)  # noqa: E731
    ss = lambda x, y: sp.sin(x - y)  # noqa: E731
    A = {}
    A["M11"] = m_s * a1**2 + m_t * (l_s + a2) ** 2 + (m_h + m_t + m_s) * L**2
    A["M12"] = -(m_t * b2 + m_s * l_t) * L * cc(q2, q1)
    A["M13"] = -m_s * b1 * cc(q3, q1)
    A["M22"] = m_t * b2**2 + m_s * l_t**2
    A["M23"] = m_s * l_t * b1 * cc(q3, q2)
    A["M33"] = m_s * b1**2
    C12 = -(m_t * b2 + m_s * l_t) * L * ss(q1, q2)
    C13 = -m_s * b1 * L * ss(q1, q3)
    C23 = m_s * l_t * b1 * ss(q3, q2)
    Cm = sp.Matrix([[0, C12 * d2, C13 * d3], [-C12 * d1, 0, C23 * d3], [-C13 * d1, -C23 * d2, 0]])
    hA = Cm * QD
    for i in range(3):
        A[f"(C qd)_{i + 1}"] = hA[i]
    A["N1"] = -(m_s * a1 + m_t * (l_s + a2) + (m_h + m_s + m_t) * L) * g * sp.sin(q1)
    A["N2"] = (m_t * b2 + m_s * l_t) * g * sp.sin(q2)
    A["N3"] = m_s * b1 * g * sp.sin(q3)
    # knee strike
    A["Jk-11"] = (-(m_s * l_t + m_t * b2) * L * cc(q1, q2) - m_s * b1 * cc(q1, q3)
                  + (m_t + m_s + m_h) * L**2 + m_s * a1**2 + m_t * (l_s + a2) ** 2)
    A["Jk-12"] = (-(m_s * l_s + m_t) * L * cc(q1, q2) + m_s * b1 * l_t * cc(q2, q3)
                  + m_t * b2**2 + m_s * l_t**2)
    A["Jk-13"] = -m_s * b1 * L * cc(q1, q3) + m_s * b1 * l_t * cc(q2, q3) + m_s * b1 * b2
    A["Jk-21"] = -(m_s * l_t + m_t * b2) * L * cc(q1, q2) - m_s * b1 * L * cc(q1, q3)
    A["Jk-22"] = m_s * b1 * l_t * cc(q2, q3) + m_s * l_t**2 + m_t * b2**2
    A["Jk-23"] = m_s * b1 * l_t * cc(q2, q3) + m_s * b1**2
    j21p = -(m_s * (b1 + l_t) + m_t * b2) * L * cc(q1, q2)
    A["Jk+11"] = j21p + m_t * (l_s + a2) ** 2 + (m_h + m_t + m_s) * L**2 + m_s * a1**2
    A["Jk+12"] = j21p + m_s * (l_t + b1) ** 2 + m_t * b2**2
    A["Jk+21"] = j21p
    A["Jk+22"] = m_s * (b1 + l_t) ** 2 + m_t * b2**2
    # knee locked
    A["ML11"] = A["M11"]
    A["ML12"] = -(m_t * b2 + m_s * (l_t + b1)) * L * cc(q2, q1)
    CL12 = (m_t * b2 + m_s * (l_t + b1)) * L * ss(q1, q2)
    A["(CL qd)_1"] = CL12 * d2 * d2
    A["(CL qd)_2"] = -CL12 * d1 * d1
    A["NL1"] = A["N1"]
    A["NL2"] = (m_t * b2 + m_s * (l_t + b1)) * g * sp.sin(q2)
    # heel strike (J- printed as [[J11, J22], [J21, 0]]: read as [[J11, J12], [J21, 0]])
    j21m = -m_s * a1 * (l_t + b1) - m_t * b2 * (l_s + a2)
    A["Jh-11"] = j21m + (m_h * L + m_t * (a2 + l_s) + m_s * a1 + m_t * (a2 + l_s) + m_s * a1) * L * cc(q1, q2)
    A["Jh-12"] = -m_s * a1 * (l_t + b1) - m_t * b2 * (l_s + a2)
    A["Jh-21"] = j21m
    A["Jh-22"] = sp.Integer(0)
    j21hp = -(m_s * (b1 + l_t) + m_t * b2) * L * cc(q1, q2)
    A["Jh+11"] = j21hp + (m_s + m_t + m_h) * L**2 + m_s * a1**2 + m_t * (a2 + l_s) ** 2
    A["Jh+12"] = j21hp + (m_s + m_t + m_h) * L**2 + m_s * a1**2 + m_t * (a2 + l_s) ** 2
    A["Jh+21"] = j21hp
    A["Jh+22"] = m_s * (l_t + b1) ** 2 + m_t * b2**2
    return A


def derived():
    D = {}
    for i in range(3):
        for j in range(i, 3):
            D[f"M{i + 1}{j + 1}"] = M[i, j]
        D[f"(C qd)_{i + 1}"] = h[i]
        D[f"N{i + 1}"] = N[i]
    for i in range(2):
        for j in range(3):
            D[f"Jk-{i + 1}{j + 1}"] = Jk_minus[i, j]
        for j in range(2):
            D[f"Jk+{i + 1}{j + 1}"] = Jk_plus[i, j]
            D[f"Jh-{i + 1}{j + 1}"] = Jh_minus[i, j]
            D[f"Jh+{i + 1}{j + 1}"] = Jh_plus[i, j]
    D["ML11"], D["ML12"] = ML[0, 0], ML[0, 1]
    D["(CL qd)_1"], D["(CL qd)_2"] = hL[0], hL[1]
    D["NL1"], D["NL2"] = NL[0], NL[1]
    return {k: v.subs(EQUAL) for k, v in D.items()}


DEFAULTS = {m_h: 0.5, m_t: 0.5, m_s: 0.05, a1: 0.375, b1: 0.125, a2: 0.175, b2: 0.325, g: 9.81}


def compare_appendix():
    A, D = appendix(), derived()
    rng = random.Random(7)
    bad = []
    for key, expr in A.items():
        worst = 0.0
        for _ in range(5):
            sub = dict(DEFAULTS)
            sub.update({m_h: rng.uniform(0.3, 2), m_t: rng.uniform(0.3, 2), m_s: rng.uniform(0.05, 1),
                        a1: rng.uniform(0.1, 0.5), b1: rng.uniform(0.1, 0.5), a2: rng.uniform(0.1, 0.5),
                        b2: rng.uniform(0.1, 0.5)})
            sub.update({q1: rng.uniform(-1, 1), q2: rng.uniform(-1, 1), q3: rng.uniform(-1, 1),
                        d1: rng.uniform(-2, 2), d2: rng.uniform(-2, 2), d3: rng.uniform(-2, 2)})
            if key.startswith(("Jh", "ML", "(CL", "NL", "Jk+")):
                sub[q3] = sub[q2]
            diff = float((expr - D[key]).subs(sub))
            scale = max(1.0, abs(float(D[key].subs(sub))))
            worst = max(worst, abs(diff) / scale)
        if worst > 1e-12:
            bad.append((key, worst, sp.simplify(D[key])))
    return bad


# ---- reference table for the Rust tests -----------------------------------------------
def leg_factors(alpha_b, right_stance):
    """(stance, swing) leg mass factors for alpha_b = left/right leg mass, the legs' sum
    kept: left 2 alpha_b / (1 + alpha_b), right 2 / (1 + alpha_b)."""
    left = 2 * alpha_b / (1 + alpha_b)
    right = 2 / (1 + alpha_b)
    return (right, left) if right_stance else (left, right)


def reference_entries(n_states, unbalanced):
    """Reference values at random states. Balanced (the first table): the legs are equal.
    Unbalanced: each entry also draws alpha_b in [0.5, 2] and which leg stands."""
    rng = random.Random(20240607 if not unbalanced else 6222)
    prec = 30
    out = []
    for k in range(n_states):
        if k == 0 and not unbalanced:
            par = dict(DEFAULTS)
        else:
            par = {m_h: rng.uniform(0.3, 2), m_t: rng.uniform(0.3, 2), m_s: rng.uniform(0.05, 1),
                   a1: rng.uniform(0.1, 0.5), b1: rng.uniform(0.1, 0.5), a2: rng.uniform(0.1, 0.5),
                   b2: rng.uniform(0.1, 0.5), g: rng.uniform(1, 20)}
        par = {kk: sp.Float(v, prec) for kk, v in par.items()}
        if unbalanced:
            alpha_b = sp.Float(rng.uniform(0.5, 2.0), prec)
            right = k % 2 == 1
        else:
            alpha_b, right = sp.Integer(1), False
        ks, kw = leg_factors(alpha_b, right)
        legs = {m_t1: ks * par[m_t], m_s1: ks * par[m_s], m_t2: kw * par[m_t], m_s2: kw * par[m_s]}
        st = {q1: rng.uniform(-0.6, 0.6), q2: rng.uniform(-0.6, 0.6), q3: rng.uniform(-0.9, 0.3),
              d1: rng.uniform(-2, 2), d2: rng.uniform(-2, 2), d3: rng.uniform(-3, 3)}
        st = {kk: sp.Float(v, prec) for kk, v in st.items()}
        u = [sp.Float(rng.uniform(-1, 1), prec) for _ in range(3)]
        sub = {**par, **legs, **st}
        Mv = M.subs(sub).evalf(prec)
        hv = h.subs(sub).evalf(prec)
        Nv = N.subs(sub).evalf(prec)
        qdd = Mv.LUsolve(sp.Matrix(u) - hv - Nv)
        Ev = (T + V).subs(sub).evalf(prec)
        # locked: q3 = q2, qd3 = qd2
        subl = {**sub, q3: st[q2], d3: st[d2]}
        MLv = ML.subs(subl).evalf(prec)
        rl = S.T * sp.Matrix(u) - hL.subs(subl).evalf(prec) - NL.subs(subl).evalf(prec)
        qddl = MLv.LUsolve(rl)
        # knee strike at the free state
        kp = Jk_plus.subs(sub).evalf(prec).LUsolve(Jk_minus.subs(sub).evalf(prec) * sp.Matrix([st[d1], st[d2], st[d3]]))
        # heel strike from the locked state
        hp = Jh_plus.subs(subl).evalf(prec).LUsolve(Jh_minus.subs(subl).evalf(prec) * sp.Matrix([st[d1], st[d2]]))

        def f(v):
            return repr(float(v))  # shortest round-trip form

        def arr(vs):
            return "[" + ", ".join(f(v) for v in vs) + "]"

        ind = "        " if unbalanced else "    "
        lines = []
        lines.append(f"{ind}Reference {{")
        lines.append(f"{ind}    params: {arr([par[x] for x in (m_h, m_t, m_s, a1, b1, a2, b2, g)])},")
        lines.append(f"{ind}    q: {arr([st[q1], st[q2], st[q3]])},")
        lines.append(f"{ind}    qd: {arr([st[d1], st[d2], st[d3]])},")
        lines.append(f"{ind}    u: {arr(u)},")
        lines.append(f"{ind}    mass: {arr(list(Mv))},")
        lines.append(f"{ind}    coriolis: {arr(list(hv))},")
        lines.append(f"{ind}    gravity: {arr(list(Nv))},")
        lines.append(f"{ind}    qdd_free: {arr(list(qdd))},")
        lines.append(f"{ind}    qdd_locked: {arr(list(qddl))},")
        lines.append(f"{ind}    energy: {f(Ev)},")
        lines.append(f"{ind}    knee_strike: {arr(list(kp))},")
        lines.append(f"{ind}    heel_strike: {arr(list(hp))},")
        lines.append(f"{ind}}}")
        if unbalanced:
            out.append(f"    ({f(alpha_b)}, {'true' if right else 'false'},")
            out.extend(lines)
            out.append("    ),")
        else:
            lines[-1] += ","
            out.extend(lines)
    return out


def reference_table(n_states=4):
    out = []
    out.append("// BEGIN GENERATED by tools/kneed_walker.py --table (do not edit by hand)")
    out.append("// [params m_h m_t m_s a1 b1 a2 b2 g], [q1 q2 q3], [qd1 qd2 qd3], [u1 u2 u3],")
    out.append("// M (row major), C(q,qd) qd, N, qdd free, qdd locked (q3 = q2), E_kin+V,")
    out.append("// knee strike qd+ (2), heel strike qd+ (2, from the locked state q3 = q2)")
    out.append("#[rustfmt::skip]")
    out.append("const REFERENCE: &[Reference] = &[")
    out.extend(reference_entries(n_states, False))
    out.append("];")
    out.append("// (alpha_b = left/right leg mass, right leg in stance, the values as above with")
    out.append("// the stance leg's masses k_st (m_t, m_s) and the swing leg's k_sw (m_t, m_s):")
    out.append("// k_left = 2 alpha_b / (1 + alpha_b), k_right = 2 / (1 + alpha_b))")
    out.append("#[rustfmt::skip]")
    out.append("const REFERENCE_UNBALANCED: &[(f64, bool, Reference)] = &[")
    out.extend(reference_entries(n_states, True))
    out.append("];")
    out.append("// END GENERATED")
    return "\n".join(out)


def write_tests():
    import pathlib

    path = pathlib.Path(__file__).resolve().parent.parent / "tests" / "kneed_walker.rs"
    text = path.read_text()
    begin = text.index("// BEGIN GENERATED")
    end = text.index("// END GENERATED") + len("// END GENERATED")
    path.write_text(text[:begin] + reference_table() + text[end:])
    print(f"wrote the reference table into {path}")


def main():
    if "--table" in sys.argv:
        print(reference_table())
        return
    if "--write-tests" in sys.argv:
        write_tests()
        return
    print("Lagrange (closed forms used in Rust):")
    ok = check_closed_forms()
    print("Strikes from angular momentum:")
    ok &= check_strike_forms()
    print("\nKnee strike J- (rows: whole system about the stance foot, swing leg about the hip):")
    sp.pprint(sp.simplify(Jk_minus))
    print("Heel strike J- (rows: about the swing foot, old stance leg about the hip):")
    sp.pprint(sp.simplify(Jh_minus))
    print("Heel strike J+ (new coordinates, evaluated at q1+ = q2-, q2+ = q1-):")
    sp.pprint(sp.simplify(Jh_plus))
    print("\nAppendix A entries that differ from the derivation (relative error, derived form):")
    for key, worst, expr in compare_appendix():
        print(f"  {key:12s} rel. err {worst:9.2e}   derived: {expr}")
    print()
    print(reference_table())
    if not ok:
        sys.exit("closed forms differ from the derivation")


if __name__ == "__main__":
    main()
