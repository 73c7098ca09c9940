#!/usr/bin/env python3
"""Derive the kneed walker with a torso and arms (thesis 8.3.1) with sympy.

Lagrange's equations of the point-mass chain (stance foot F at the origin,
e(q) = (-sin q, cos q)):
    hip H = L e(q1), swing thigh H - b2 e(q2), swing shank H - l_t e(q2) - b1 e(q3),
    torso T = H + l_tor e(qt), shoulder S = H + l_sh e(qt), arms S - l_arm e(qa|qb)
and checks, symbolically:
  * eq. 8.3: the stance row's torso terms are m_tor l_tor L cos(q1 - qt) qt'' and
    m_tor l_tor L sin(q1 - qt) qt'^2 (on the left side), with M11 and N1 carrying m_tor
    (and the arms) in the hip mass;
  * eq. 8.4: the torso row is m l^2 qt'' = u + m l (g sin qt - L cos(q1 - qt) q1''
    + L sin(q1 - qt) q1'^2): the thesis prints "- L sin", a sign typo;
  * the model's closed form M_ij = K_ij cos(qi - qj), (C q')_i = sum_j K_ij sin(qi - qj)
    qj'^2, N_i = -g G_i sin qi (crates/moit-core/src/models/kneed_walker_torso/chain.rs).
With --table it prints M and the accelerations at one state, with the default parameters
(k_tor = 20, reaction on the stance leg, d_arm = 0.01), which tests/thesis_8_3_torso.rs
compares against to 1e-12.
"""
import sys
import sympy as sp

t = sp.symbols("t")
g, L, lt, ls, a1, b1, a2, b2 = sp.symbols("g L l_t l_s a1 b1 a2 b2", positive=True)
mh, mt, ms, mtor, ltor, lsh, marm, larm = sp.symbols(
    "m_h m_t m_s m_tor l_tor l_sh m_arm l_arm", positive=True)
names = ["q1", "q2", "q3", "qt", "qa", "qb"]
q = [sp.Function(n)(t) for n in names]
qd = [sp.diff(x, t) for x in q]


def e(a):
    return sp.Matrix([-sp.sin(a), sp.cos(a)])


H = L * e(q[0])
S = H + lsh * e(q[3])
masses = [
    (ms, a1 * e(q[0])),
    (mt, (ls + a2) * e(q[0])),
    (mh, H),
    (mt, H - b2 * e(q[1])),
    (ms, H - lt * e(q[1]) - b1 * e(q[2])),
    (mtor, H + ltor * e(q[3])),
    (marm, S - larm * e(q[4])),
    (marm, S - larm * e(q[5])),
]
T = sum(m * (sp.diff(r, t).T * sp.diff(r, t))[0] for m, r in masses) / 2
V = sum(m * g * r[1] for m, r in masses)
Lag = T - V
eqs = [sp.simplify(sp.diff(sp.diff(Lag, qd[i]), t) - sp.diff(Lag, q[i])) for i in range(6)]
qdd = [sp.diff(x, t, 2) for x in q]
M = sp.Matrix(6, 6, lambda i, j: sp.simplify(sp.diff(eqs[i], qdd[j])))
rest = [sp.simplify(eqs[i] - sum(M[i, j] * qdd[j] for j in range(6))) for i in range(6)]

# The closed form of chain.rs.
coef = [
    [a1, 0, 0, 0, 0, 0], [ls + a2, 0, 0, 0, 0, 0], [L, 0, 0, 0, 0, 0],
    [L, -b2, 0, 0, 0, 0], [L, -lt, -b1, 0, 0, 0], [L, 0, 0, ltor, 0, 0],
    [L, 0, 0, lsh, -larm, 0], [L, 0, 0, lsh, 0, -larm],
]
mm = [m for m, _ in masses]
K = [[sum(mm[k] * coef[k][i] * coef[k][j] for k in range(8)) for j in range(6)] for i in range(6)]
G = [sum(mm[k] * coef[k][i] for k in range(8)) for i in range(6)]
ok = True
for i in range(6):
    for j in range(6):
        if sp.simplify(M[i, j] - K[i][j] * sp.cos(q[i] - q[j])) != 0:
            print("M mismatch", i, j)
            ok = False
    closed = sum(K[i][j] * sp.sin(q[i] - q[j]) * qd[j] ** 2 for j in range(6)) - g * G[i] * sp.sin(q[i])
    if sp.simplify(rest[i] - closed) != 0:
        print("C/N mismatch", i)
        ok = False

# Eq. 8.3: the stance row's torso terms.
print("M[q1, qt] =", sp.factor(M[0, 3].subs({marm: 0})))
c13 = sp.expand(sp.simplify(rest[0].subs({marm: 0}))).coeff(qd[3] ** 2)
print("stance row, coefficient of qt'^2 =", sp.simplify(c13))
assert sp.simplify(c13 - mtor * ltor * L * sp.sin(q[0] - q[3])) == 0
print("M11 - kneed walker's M11 =", sp.simplify(
    M[0, 0] - (ms * a1**2 + mt * (ls + a2) ** 2 + (mh + mt + ms) * L**2)))
# Eq. 8.4, arms left out: m l^2 qt'' = u + m l (g sin qt - L cos(q1-qt) q1'' + X q1'^2).
row = sp.expand(eqs[3].subs({marm: 0}))
X = sp.simplify(-row.coeff(qd[0] ** 2) / (mtor * ltor))
print("eq. 8.4: the q1'^2 term is m l (%s) q1'^2: the thesis prints -L sin(q1 - qt)" % X)
assert sp.simplify(X - L * sp.sin(q[0] - q[3])) == 0
print("closed form of chain.rs:", "agrees" if ok else "DIFFERS")

if "--table" in sys.argv:
    vals = {g: 9.81, a1: 0.375, b1: 0.125, a2: 0.175, b2: 0.325, ls: 0.5, lt: 0.5, L: 1.0,
            mh: 0.5, mt: 0.5, ms: 0.05, mtor: 0.5, ltor: 0.3, lsh: 0.3, marm: 0.05, larm: 0.25}
    st = [0.2, -0.3, -0.4, 0.05, -0.1, 0.15]
    rt = [-1.1, 0.3, -0.2, 0.4, -0.5, 0.25]
    sub = {}
    for i in range(6):
        sub[qdd[i]] = sp.Symbol("A%d" % i)
        sub[qd[i]] = rt[i]
    sub2 = {q[i]: st[i] for i in range(6)}
    k, d_arm = 20, sp.Rational(1, 100)
    tau = -k * 0.5 * 0.3 * 9.81 * sp.sin(st[3])
    f = [-tau, 0, 0, tau, 0, 0]
    for arm in (4, 5):
        ta = -d_arm * (rt[arm] - rt[3])
        f[arm] += ta
        f[3] -= ta
    system = [sp.N((eqs[i].subs(sub).subs(sub2).subs(vals)) - f[i], 30) for i in range(6)]
    sol = sp.solve(system, [sp.Symbol("A%d" % i) for i in range(6)])
    print("state", st, rt)
    print("qdd", [float(sol[sp.Symbol("A%d" % i)]) for i in range(6)])
    Mn = M.subs(sub2).subs(vals)
    print("M row 1", [float(Mn[0, j]) for j in range(6)])
