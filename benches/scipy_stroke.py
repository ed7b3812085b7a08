"""The default stroke (closed-form film) as a plain SciPy script: the
baseline of the integrator benchmark in BENCHMARKS.md.

The same model as `stiction run --set film.model=closed-form`: lift-off at
the exact angle where Eq. 18 reaches P_s, the film phase with Eqs. 13, 15
and 17 (flat seat, no meniscus), rupture at damping ratio 5, then the
filling cylinder, seat impacts with restitution, re-seating below 1 mm/s,
the spring stop and P_c = P_s as events with a restart, the seated phase
exact (P V^n constant). `solve_ivp(method="Radau")` with dense output and
terminal events.

Run: python benches/scipy_stroke.py [RTOL ...]   (needs numpy and scipy)
Prints, per rtol, the best of 5 wall times and the rupture, first-impact
and closing angles.
"""

import math
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

# The representative case of docs/model.md.
D, S, LAM, ALPHA = 0.04, 0.032, 2.0, 0.05
OMEGA = 2 * math.pi * 1750 / 60
PS, PD, N, TS, RG = 2e5, 5e5, 1.16, 253.0, 85.2
RI, X, M, K1, K2, HS = 7e-3, 1.2, 1.5e-3, 5000.0, 60000.0, 1.5e-3
CD, CF, E = 0.7, 1.0, 0.3
H0, MU = 25.4e-6, 400e-6 * 950.0
ZETA_R, END_DEG = 5.0, 240.0

AC = math.pi * D * D / 4
AP = math.pi * RI * RI
PHI_V = -(1 - X**4 + (X * X - 1) ** 2 / math.log(X))
C_H3 = PHI_V * 3 * math.pi * MU * RI**4 / 2  # c(h) h^3
GAS = AP * (X * X - 1) / (2 * math.log(X))  # F_g per Pa
T_END = math.radians(END_DEG) / OMEGA
TD = TS * (PD / PS) ** ((N - 1) / N)
RHO_S = PS / (RG * TS)
CRIT = (2 / (N + 1)) ** (N / (N - 1))
H_RUPTURE = (C_H3 / (2 * ZETA_R * math.sqrt(K1 * M))) ** (1 / 3)


def volume(t):
    th = OMEGA * t
    s = math.sin(th)
    return AC * S * (ALPHA + LAM + 0.5 * (1 - math.cos(th)) - math.sqrt(LAM * LAM - 0.25 * s * s))


def volume_rate(t):
    th = OMEGA * t
    s = math.sin(th)
    return OMEGA * AC * S * (0.5 * s + math.sin(2 * th) / (8 * math.sqrt(LAM * LAM - 0.25 * s * s)))


VC = volume(0.0)


def sealed(t):
    return PD * (VC / volume(t)) ** N


def spring(z):
    return K1 * z if z <= HS else K1 * HS + K2 * (z - HS)


def flux(p_up, rho_up, p_down):
    r = p_down / p_up
    if r >= 1:
        return 0.0
    if r <= CRIT:
        return CD * math.sqrt(N * p_up * rho_up) * (2 / (N + 1)) ** ((N + 1) / (2 * (N - 1)))
    return CD * math.sqrt(2 * N / (N - 1) * p_up * rho_up * r ** (2 / N) * (1 - r ** ((N - 1) / N)))


def film_rhs(t, y):
    z, v = y
    h = H0 + z
    f = GAS * (PS - sealed(t)) - C_H3 / h**3 * v
    return [v, (f - spring(z)) / M]


def free_rhs(t, y):
    z, v, p, m = y
    vol = volume(t)
    a = min(2 * math.pi * RI * max(z, 0.0), AP)
    if a == 0.0:
        mdot = 0.0
    elif p < PS:
        mdot = a * flux(PS, RHO_S, p)
    else:
        mdot = -a * flux(p, m / vol, PS)
    t_in = TS if mdot > 0 else p * vol / (m * RG)
    dp = N / vol * RG * t_in * mdot - N * p * volume_rate(t) / vol
    return [v, (CF * AP * (PS - p) - spring(z)) / M, dp, mdot]


def event(f, direction):
    f.terminal = True
    f.direction = direction
    return f


def stroke(rtol):
    """One stroke from TDC; returns rupture, first impact and closing, deg."""
    deg = lambda t: math.degrees(OMEGA * t)
    atol_film = [1e-11, 1e-8]
    atol_free = [1e-11, 1e-8, 1e-3, 1e-16]
    t = brentq(lambda t: sealed(t) - PS, 1e-9, T_END, xtol=1e-15)
    y = [0.0, 0.0]
    rupture = first_impact = closing = None
    # The film phase: rupture, return to the seat, the stop.
    evs = [
        event(lambda t, y: H0 + y[0] - H_RUPTURE, 1),
        event(lambda t, y: y[0], -1),
    ]
    while rupture is None:
        sol = solve_ivp(film_rhs, (t, T_END), y, method="Radau", rtol=rtol, atol=atol_film, events=evs)
        t, y = sol.t[-1], list(sol.y[:, -1])
        if sol.status != 1:
            return None
        if len(sol.t_events[0]):
            rupture = deg(t)
        elif len(sol.t_events[1]):
            return None  # back on the seat: not the default case
    p = sealed(t)
    tc = TD * (p / PD) ** ((N - 1) / N)
    y = [max(y[0], 0.0), y[1], p, p * volume(t) / (RG * tc)]

    def side(g, rate, scale):
        # After a restart on (or within round-off of) an event surface,
        # watch only the crossing back.
        if abs(g) <= 1e-9 * scale:
            return -1 if rate > 0 else 1
        return -1 if g > 0 else 1

    first_step = None
    while t < T_END * (1 - 1e-14):
        f = free_rhs(t, y)
        evs = [
            event(lambda t, y: y[0], -1),
            event(lambda t, y: y[0] - HS, side(y[0] - HS, y[1], HS)),
            event(lambda t, y: y[2] - PS, side(y[2] - PS, f[2], PS)),
        ]
        sol = solve_ivp(
            free_rhs, (t, T_END), y, method="Radau", rtol=rtol, atol=atol_free, events=evs,
            first_step=first_step,
        )
        t, y = sol.t[-1], list(sol.y[:, -1])
        first_step = None
        if sol.status != 1:
            break
        if len(sol.t_events[0]):
            if first_impact is None:
                first_impact = deg(t)
            rebound = -E * y[1]
            y[0] = 0.0
            if rebound < 1e-3 and CF * AP * (PS - y[2]) <= 0:
                closing = deg(t)
                # Seated: P V^n constant until the gas force opens it again.
                ts, ps = t, y[2]
                p_at = lambda t: ps * (volume(ts) / volume(t)) ** N
                if p_at(T_END) < PS:
                    t = brentq(lambda t: p_at(t) - PS, ts, T_END, xtol=1e-15)
                    y = [0.0, 1e-3 * 0, p_at(t), y[3]]
                    closing = None
                else:
                    t = T_END
            else:
                y[1] = max(rebound, 1e-3)
                # A hop off the seat lasts 2 v / a: a first step longer than
                # that would step over the next impact unseen.
                a = (CF * AP * (PS - y[2]) - spring(0.0)) / M
                if a < 0:
                    first_step = 0.05 * y[1] / -a
    return rupture, first_impact, closing


def main():
    rtols = [float(a) for a in sys.argv[1:]] or [1e-6]
    for rtol in rtols:
        best = math.inf
        for _ in range(5):
            t0 = time.perf_counter()
            r = stroke(rtol)
            best = min(best, time.perf_counter() - t0)
        print(f"rtol {rtol:g}: {best * 1e3:.1f} ms, rupture {r[0]!r} deg, first impact {r[1]!r} deg, closing {r[2]!r} deg")


if __name__ == "__main__":
    main()
