"""The report's comparison with the baselines: where the S-SOSM controllers do not beat a
baseline, the note names the figure, both values and the margin, and what that baseline
does worse than every S-SOSM controller."""
import math

from moto_brake_campaign.report import baseline_notes, summary_table

KEYS = ("runs", "failed", "distance_ratio_median", "distance_ratio_p95", "distance_ratio_max",
        "lock_runs", "lift_runs", "pitch_over_runs", "rmse_median")


def summary(**rows):
    return {"controllers": {name: dict(zip(KEYS, values)) for name, values in rows.items()}}


def test_a_baseline_better_on_some_figures_is_named_with_the_margin():
    s = summary(sosm=(30, 0, 1.10, 1.30, math.inf, 6, 14, 1, 0.09),
                abs=(30, 0, 1.04, 1.20, 1.27, 2, 13, 0, 0.03),
                pi=(30, 0, 1.01, 1.04, 1.05, 3, 16, 0, 0.02),
                rule_abs=(30, 0, 1.16, 1.37, 1.37, 5, 20, 0, 0.07))
    pi, rule = baseline_notes(s)
    assert pi == ("- `pi` is better than every S-SOSM controller on ratio median 1.010 "
                  "against 1.040 (abs, by 0.030); ratio p95 1.040 against 1.200 (abs, by "
                  "0.160); ratio max 1.050 against 1.270 (abs, by 0.220); J_s median 0.0200 "
                  "against 0.0300 (abs, by 0.0100). It is worse than every one on lift runs "
                  "16 against at most 14.")
    assert rule == "- `rule_abs`: no figure better than the best S-SOSM controller's."


def test_an_infinite_best_gives_no_margin_and_the_table_shows_inf():
    s = summary(fs_sosm=(10, 0, 1.2, math.inf, math.inf, 0, 0, 3, 0.05),
                rule_abs=(10, 0, 1.5, 4.1, 4.7, 0, 0, 0, 0.12))
    (note,) = baseline_notes(s)
    assert "ratio p95 4.100 against inf (fs_sosm);" in note
    assert "pitch-over runs 0 against 3 (fs_sosm, by 3)" in note
    assert summary_table(s)[2] == ("| fs_sosm | 10 | 0 | 1.200 | inf | inf | 0 | 0 | 3 | 0.0500 "
                                   "| - | - | - |")


def test_no_baseline_no_note():
    assert baseline_notes(summary(sosm=(1, 0, 1.0, 1.0, 1.0, 0, 0, 0, 0.1))) == []
