"""Paired statistics of the bench report against known values: exact McNemar (scipy's
binomial test), Holm's step-down correction (hand-computed), the seeded paired bootstrap
(reproducible, close to the normal interval on a large sample)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats

from agent.bench.stats import holm, mcnemar, mcnemar_exact, paired_bootstrap


@pytest.mark.parametrize(("a_only", "b_only"), [(0, 0), (1, 9), (9, 1), (3, 4), (0, 6),
                                                (12, 30), (50, 50), (7, 0)])
def test_exact_mcnemar_is_the_binomial_test_of_the_discordant_pairs(a_only, b_only):
    n = a_only + b_only
    expected = 1.0 if n == 0 else stats.binomtest(a_only, n, 0.5).pvalue
    assert mcnemar_exact(a_only, b_only) == pytest.approx(expected, rel=1e-12)


def test_mcnemar_known_value_and_pairs():
    # 1 against 9 discordant pairs: p = 2 (1 + 10) / 2^10
    assert mcnemar_exact(1, 9) == pytest.approx(22 / 1024)
    a = [True] * 10 + [False] * 9 + [True] + [False] * 5
    b = [True] * 10 + [True] * 9 + [False] + [False] * 5
    result = mcnemar(a, b, key="t")
    assert (result.a_only, result.b_only, result.n) == (1, 9, 25)
    assert result.p == pytest.approx(22 / 1024)
    assert result.diff == pytest.approx(-8 / 25)
    assert result.low <= result.diff <= result.high < 0
    with pytest.raises(ValueError):
        mcnemar([True], [True, False])
    with pytest.raises(ValueError):
        mcnemar_exact(-1, 3)


def test_holm_step_down():
    assert holm([0.01, 0.04, 0.03, 0.005]) == pytest.approx([0.03, 0.06, 0.06, 0.02])
    assert holm([0.5, 0.6]) == pytest.approx([1.0, 1.0])
    adjusted = holm([0.02, math.nan, 0.04])  # nan is not a test: family of two
    assert adjusted[0] == pytest.approx(0.04) and math.isnan(adjusted[1])
    assert adjusted[2] == pytest.approx(0.04)
    assert holm([]) == []


def test_paired_bootstrap_is_seeded_and_matches_the_normal_interval():
    rng = np.random.default_rng(5)
    d = rng.normal(0.5, 1.0, 400)
    a = paired_bootstrap(d, key="score|x|y")
    assert a == paired_bootstrap(d, key="score|x|y")  # reproducible
    assert a != paired_bootstrap(d, key="score|y|x")
    assert a.diff == pytest.approx(float(d.mean()))
    half = 1.959963984540054 * d.std(ddof=1) / math.sqrt(len(d))
    assert a.low == pytest.approx(a.diff - half, abs=0.1 * half)
    assert a.high == pytest.approx(a.diff + half, abs=0.1 * half)
    assert a.p < 0.001 and a.check_p == pytest.approx(stats.wilcoxon(d).pvalue)
    x = rng.normal(0.0, 1.0, 200)
    null = paired_bootstrap(np.concatenate([x, -x]), key="null")  # mean exactly 0
    assert null.p > 0.05 and null.low < 0 < null.high


def test_paired_bootstrap_degenerate_samples():
    assert math.isnan(paired_bootstrap([], key="k").diff)
    zero = paired_bootstrap([0.0, 0.0, 0.0], key="k")
    assert zero.diff == 0.0 and zero.p == 1.0
    one = paired_bootstrap([2.0], key="k")
    assert one.diff == 2.0 and one.n == 1


# ---- the paired section of the bench report, on synthetic paired rows ----
def _rows(strategy: str, faults: str, completed: list[bool], score: list[int]) -> list[dict]:
    return [{"task_index": 1 + k % 2, "task": "T", "strategy": strategy, "faults": faults,
             "seed": k // 2, "mode": "kinematic",
             "status": "COMPLETED" if ok else "PARTIAL", "goals_total": 5,
             "goals_achieved": 5 if ok else 3, "goals_ceiling": 5 if k % 7 else 4,
             "score": s, "score_2016": s // 2, "sim_time_s": 150.0 + k % 5,
             "failed_actions": 0, "replans": 0, "fault_log": ""}
            for k, (ok, s) in enumerate(zip(completed, score, strict=True))]


def test_paired_tests_find_a_clear_difference_and_say_so_plainly():
    from agent.bench import report

    n = 40
    rng = np.random.default_rng(1)
    good = [bool(x) for x in rng.random(n) < 0.9]
    bad = [g and bool(x) for g, x in zip(good, rng.random(n) < 0.4, strict=True)]
    rows = (_rows("alpha", "moderate", good, [1500 + int(x) for x in rng.integers(0, 50, n)])
            + _rows("beta", "moderate", bad, [1200 + int(x) for x in rng.integers(0, 50, n)])
            + _rows("alpha", "none", [True] * n, [1900] * n)
            + _rows("beta", "none", [True] * n, [1900] * n))
    tests = report.paired_tests(rows, ["none", "moderate"], resamples=2000)
    at = {(t.faults, t.metric): t for t in tests}
    success = at[("moderate", "success")]
    a_only = sum(g and not b for g, b in zip(good, bad, strict=True))
    assert (success.result.a_only, success.result.b_only) == (a_only, 0)
    assert success.result.p == pytest.approx(stats.binomtest(a_only, a_only, 0.5).pvalue)
    assert success.p_holm == success.result.p  # one pair: Holm leaves it
    assert success.significant and at[("moderate", "score")].significant
    assert not at[("none", "score")].significant
    text = report.paired_text(tests, report.summarize(rows, ["none", "moderate"]))
    assert "Under `moderate`, alpha completes more episodes than beta" in text
    assert "Under `moderate`, alpha scores more than beta: by " in text
    assert ("Under `none`, no difference between the strategies is significant after "
            "Holm's correction") in text
    # reproducible: the same rows give the same report
    assert text == report.paired_text(report.paired_tests(rows, ["none", "moderate"],
                                                          resamples=2000),
                                      report.summarize(rows, ["none", "moderate"]))


def test_holm_runs_over_the_strategy_pairs_of_a_profile():
    from agent.bench import report

    n = 30
    rows = []
    for name, shift in (("a", 0), ("b", 0), ("c", 0)):
        rows += _rows(name, "moderate", [True] * n, [1000 + shift + (k * 37) % 11
                                                      for k in range(n)])
    tests = [t for t in report.paired_tests(rows, ["moderate"], resamples=500)
             if t.metric == "score"]
    assert len(tests) == 3  # a-b, a-c, b-c
    raw = [report.decision_p(t.result) for t in tests]
    assert [t.p_holm for t in tests] == pytest.approx(holm(raw))


def test_wilcoxon_p_is_scipys_value_without_its_slow_permutation_test(monkeypatch):
    """Small samples with ties or zeros (scipy's exact sign-flip test) and others (scipy
    itself): the same p-value as scipy.stats.wilcoxon; the enumeration never calls it."""
    from scipy import stats as sp

    from agent.bench import stats as bench_stats

    samples = [np.array(d, dtype=float) for d in (
        [1, 1, 2, -3, 0, 2.5, -1, 4, 4], [0.5, -0.5, 0.5, 1, 0, 0], [3, 3, 3, -1],
        [-2, -2, -1, -7, 0, -1, -3, -3, -4, -4, -5, -6, 0.25],
        [1.25, -0.5, 2.0, 3.5, -4.0],  # no ties, no zeros: scipy's exact test
        list(range(1, 16)),  # longer than 13: scipy's own
    )]
    expected = [float(sp.wilcoxon(d).pvalue) for d in samples]
    real = sp.wilcoxon

    def no_permutations(d, *args, **kwargs):
        zeros_or_ties = np.any(d == 0) or len(np.unique(np.abs(d))) < len(d)
        assert not (len(d) <= 13 and zeros_or_ties), "enumerated, not scipy's test"
        return real(d, *args, **kwargs)

    monkeypatch.setattr(sp, "wilcoxon", no_permutations)
    assert [bench_stats.wilcoxon_p(d) for d in samples] == expected
