"""The flow-field ratio of a sweep against a parameter K: a power law fitted in log-log with its
chi^2, and the K at which the ratio reaches a reference value, read off the fit and, where one
power law does not describe the points, by interpolation between the two bracketing points.

Errors of a ratio r become errors of log r (sigma_r / r). All functions are pure (no files)."""
import math

from scipy import stats

# A fit whose chi^2 has a probability below this is taken not to describe the points.
POOR_FIT_PROBABILITY = 0.01


def fit_power_law(ks, ratios, errors):
    """Weighted least squares of log r = a + s log K. Returns a dict with intercept a, slope s,
    slope_error, chi2, dof and probability (of a chi^2 at least this large if the law held), or
    None with fewer than two distinct K."""
    xs = [math.log(k) for k in ks]
    if len(set(xs)) < 2:
        return None
    ys = [math.log(r) for r in ratios]
    ws = [(r / e) ** 2 for r, e in zip(ratios, errors)]
    sw = sum(ws)
    mx = sum(w * x for w, x in zip(ws, xs)) / sw
    my = sum(w * y for w, y in zip(ws, ys)) / sw
    sxx = sum(w * (x - mx) ** 2 for w, x in zip(ws, xs))
    slope = sum(w * (x - mx) * (y - my) for w, x, y in zip(ws, xs, ys)) / sxx
    intercept = my - slope * mx
    chi2 = sum(w * (y - intercept - slope * x) ** 2 for w, x, y in zip(ws, xs, ys))
    dof = len(xs) - 2
    probability = float(stats.chi2.sf(chi2, dof)) if dof > 0 else float("nan")
    # The intercept's and slope's covariance, for the crossing's error.
    return {"intercept": intercept, "slope": slope, "slope_error": math.sqrt(1.0 / sxx),
            "intercept_variance": 1.0 / sw + mx * mx / sxx, "covariance": -mx / sxx,
            "chi2": chi2, "dof": dof, "probability": probability}


def fit_crossing(fit, reference):
    """The K at which the fitted law reaches `reference`, and its error from the fit's
    covariance: (K, error), or None for a flat law."""
    if fit is None or fit["slope"] == 0:
        return None
    a, s = fit["intercept"], fit["slope"]
    log_k = (math.log(reference) - a) / s
    # d log K / d a = -1 / s, d log K / d s = -log K / s
    variance = (fit["intercept_variance"] + 2 * log_k * fit["covariance"]
                + log_k ** 2 * fit["slope_error"] ** 2) / s ** 2
    k = math.exp(log_k)
    return k, k * math.sqrt(max(variance, 0.0))


def local_crossing(ks, ratios, errors, reference):
    """The K at which the ratio reaches `reference`, by straight-line interpolation in log-log
    between the two neighbouring points (in increasing K) whose ratios bracket it, and its error
    from theirs: (K, error, K_below, K_above), or None if no neighbouring pair brackets it."""
    points = sorted(zip(ks, ratios, errors))
    target = math.log(reference)
    for (k1, r1, e1), (k2, r2, e2) in zip(points, points[1:]):
        y1, y2 = math.log(r1), math.log(r2)
        if (y1 - target) * (y2 - target) > 0 or y1 == y2:
            continue
        x1, x2 = math.log(k1), math.log(k2)
        f = (target - y1) / (y2 - y1)
        log_k = x1 + f * (x2 - x1)
        # d log K / d y1 = (x2 - x1) (f - 1) / (y2 - y1), d log K / d y2 = -(x2 - x1) f / (y2 - y1)
        d1 = (x2 - x1) * (f - 1) / (y2 - y1)
        d2 = -(x2 - x1) * f / (y2 - y1)
        sigma = math.sqrt((d1 * e1 / r1) ** 2 + (d2 * e2 / r2) ** 2)
        k = math.exp(log_k)
        return k, k * sigma, k1, k2
    return None
