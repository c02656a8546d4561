"""95% intervals for the evaluation's success rates: a proportion (Wilson) and the base/new harmonic mean.

A success rate is ``k`` hits of ``n`` objects. Its interval is the **Wilson score interval** (Wilson 1927):
the ``p`` for which ``|k/n - p| <= z sqrt(p (1 - p) / n)``, i.e.

    centre = (p^ + z^2 / 2n) / (1 + z^2 / n),  half = z / (1 + z^2 / n) * sqrt(p^ (1 - p^) / n + z^2 / 4n^2),

with ``p^ = k / n`` and ``z`` the 97.5% normal quantile (1.95996...). Unlike ``p^ +- z se`` it stays inside
[0, 1] and does not shrink to a point at 0 or n hits (0 of 10 gives [0, 0.278]).

``H = 2ab / (a + b)`` combines two rates measured on different objects (base ``a``, new ``b``), taken as
independent. Its interval propagates theirs with the delta method, using each rate's Wilson limits in
place of ``+- z se`` (the MOVER construction of Zou and Donner, 2008), with the slopes
``dH/da = 2 b^2 / (a + b)^2`` and ``dH/db = 2 a^2 / (a + b)^2`` (both >= 0):

    lower = H - sqrt((dH/da (a - a_lo))^2 + (dH/db (b - b_lo))^2)
    upper = H + sqrt((dH/da (a_hi - a))^2 + (dH/db (b_hi - b))^2),

and never beyond ``[H(a_lo, b_lo), H(a_hi, b_hi)]``, the values H takes while both rates stay in their
intervals (H grows with both). With Wald limits this is the plain delta method; with Wilson limits it
keeps a width when a rate is 0 or 1 and follows their asymmetry. The bound matters only where the
linearisation overshoots, near a rate of 0 (0 of 5 base and 3 of 4 new: the slope 2 at a = 0 would put
the upper limit at 0.87, where H cannot pass 0.60). When ``a = b = 0`` the slopes are undefined and the
interval is that range, ``[0, H(a_hi, b_hi)]``. The interval is approximate, as good as the linearisation
of H over the two intervals, which a few hundred objects a side keep narrow.
"""

from __future__ import annotations

import math

from stages.grasp.metric import harmonic_mean

Z95 = 1.959963984540054  # the 97.5% quantile of the standard normal


def wilson_interval(hits: int, n: int, z: float = Z95) -> tuple[float, float] | None:
    """Wilson score interval of ``hits`` successes in ``n`` trials, as (lower, upper) in [0, 1]; None
    when ``n == 0``. ValueError when ``hits`` is not in [0, n]."""
    if not 0 <= hits <= n:
        raise ValueError(f"need 0 <= hits <= n; got hits={hits}, n={n}")
    if n == 0:
        return None
    p = hits / n
    zz = z * z / n
    centre = (p + zz / 2.0) / (1.0 + zz)
    half = z / (1.0 + zz) * math.sqrt(p * (1.0 - p) / n + zz / (4.0 * n))
    # at 0 or n hits the limit is exactly 0 or 1 (centre - half rounds to about 1e-17 off it)
    return (0.0 if hits == 0 else max(0.0, centre - half)), (1.0 if hits == n else min(1.0, centre + half))


def harmonic_interval(base_hits: int, base_n: int, new_hits: int, new_n: int,
                      z: float = Z95) -> tuple[float, float] | None:
    """Interval of ``H = harmonic_mean(base rate, new rate)`` (module doc); None when either side has no
    objects."""
    ia, ib = wilson_interval(base_hits, base_n, z), wilson_interval(new_hits, new_n, z)
    if ia is None or ib is None:
        return None
    a, b = base_hits / base_n, new_hits / new_n
    if a + b == 0.0:
        return 0.0, harmonic_mean(ia[1], ib[1])  # ia[0] = ib[0] = 0
    h = harmonic_mean(a, b)
    da, db = 2.0 * b * b / (a + b) ** 2, 2.0 * a * a / (a + b) ** 2
    lower = h - math.hypot(da * (a - ia[0]), db * (b - ib[0]))
    upper = h + math.hypot(da * (ia[1] - a), db * (ib[1] - b))
    # never beyond the values H takes over the two intervals (where the linearisation overshoots them)
    return max(lower, harmonic_mean(ia[0], ib[0])), min(upper, harmonic_mean(ia[1], ib[1]))
