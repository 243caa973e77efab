"""The paper's statistics: Welch's unequal-variance t-test on win percentages (Tables 1 and 2).

The paper used Excel's "t-Test: Two-Sample Assuming Unequal Variances"; its rows are reproduced
with scipy: t Stat, P(T<=t) one-tail (half the two-tailed p, as Excel reports it), t Critical
one-tail, P(T<=t) two-tail, t Critical two-tail, plus the Welch-Satterthwaite degrees of freedom.
"""
from __future__ import annotations

import warnings
from dataclasses import asdict, dataclass
from typing import Sequence

import numpy as np


@dataclass
class WelchResult:
    mean_a: float
    mean_b: float
    var_a: float
    var_b: float
    n_a: int
    n_b: int
    df: float
    t_stat: float
    p_one_tail: float
    t_critical_one_tail: float
    p_two_tail: float
    t_critical_two_tail: float
    alpha: float

    def as_dict(self) -> dict:
        return asdict(self)


def welch_ttest(a: Sequence[float], b: Sequence[float], alpha: float = 0.05) -> WelchResult:
    """Welch's t-test of sample ``a`` against sample ``b`` (each needs at least two values)."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    if len(a) < 2 or len(b) < 2:
        raise ValueError("the t-test needs at least two values per sample (give --battles at least two counts)")
    from scipy import stats           # on use: scipy.stats takes about a second to import
    with warnings.catch_warnings():   # constant samples (e.g. always 100 %) give nan, said in the table
        warnings.simplefilter("ignore", RuntimeWarning)
        res = stats.ttest_ind(a, b, equal_var=False)
    va, vb = a.var(ddof=1), b.var(ddof=1)
    df = float(res.df)
    t = float(res.statistic)
    p2 = float(res.pvalue)
    return WelchResult(mean_a=float(a.mean()), mean_b=float(b.mean()), var_a=float(va), var_b=float(vb),
                       n_a=len(a), n_b=len(b), df=df, t_stat=t, p_one_tail=p2 / 2,
                       t_critical_one_tail=float(stats.t.ppf(1 - alpha, df)),
                       p_two_tail=p2, t_critical_two_tail=float(stats.t.ppf(1 - alpha / 2, df)),
                       alpha=alpha)


def mean_ci95(values: Sequence[float]) -> tuple[float, float]:
    """Student-t 95% interval of a mean (the point value twice for fewer than two values)."""
    v = np.asarray(values, dtype=float)
    if len(v) < 2:
        m = float(v.mean()) if len(v) else 0.0
        return m, m
    from scipy import stats
    half = stats.t.ppf(0.975, len(v) - 1) * v.std(ddof=1) / np.sqrt(len(v))
    return float(v.mean() - half), float(v.mean() + half)
