"""The paper's reported numbers (TA-WBC, RA-L 2026: Table II and Table III), and the method names.

One place for them: tawbc-report prints our figures beside these, docs/RESULTS.md quotes them.
``None`` is a cell the paper leaves empty ("-").
"""

from __future__ import annotations

# the columns, in the paper's order
TABLE2_COLUMNS = ("V_w_s", "V_w_w", "l_ter", "E_v", "E_yaw", "E_eep", "E_eeo", "r_c")
TABLE3_COLUMNS = ("V_w_s", "V_w_w", "l_ter", "E_v", "E_yaw", "E_eep", "E_eeo", "pitch_range", "r_c")
COLUMN_TITLES = {
    "V_w_s": "V_w^s (m^3)",
    "V_w_w": "V_w^w (m^3)",
    "l_ter": "l_ter",
    "E_v": "E_v (m/s)",
    "E_yaw": "E_yaw (rad/s)",
    "E_eep": "E_eep (m)",
    "E_eeo": "E_eeo (rad)",
    "pitch_range": "pitch range (rad)",
    "r_c": "r_c (%)",
    "success": "success",
}


def _row(columns, values):
    return dict(zip(columns, values, strict=True))


# Table II: simulation results on simple (quasi-level) and complex terrain
TABLE2 = {
    "simple": {
        "BL+IK": _row(TABLE2_COLUMNS, (0.710, 0.678, None, 0.032, 0.080, 0.076, 0.153, None)),
        "Blind WBC": _row(TABLE2_COLUMNS, (0.865, 0.833, None, 0.074, 0.112, 0.034, 0.086, None)),
        "TA-WBC": _row(TABLE2_COLUMNS, (0.884, 0.847, None, 0.059, 0.131, 0.025, 0.118, None)),
    },
    "complex": {
        "BL+IK": _row(TABLE2_COLUMNS, (0.683, 0.520, 6.26, 0.223, 0.460, 0.316, 0.410, 18.78)),
        "PL+IK": _row(TABLE2_COLUMNS, (0.683, 0.578, 9.00, 0.082, 0.227, 0.155, 0.256, 0.97)),
        "TA-WBC": _row(TABLE2_COLUMNS, (0.825, 0.714, 9.00, 0.109, 0.252, 0.042, 0.144, 0.56)),
    },
}

# Table III: ablations over complex terrain
TABLE3 = {
    "(a)": _row(TABLE3_COLUMNS, (0.766, 0.545, 5.57, 0.205, 0.431, 0.289, 0.372, 0.154, 24.37)),
    "(b)": _row(TABLE3_COLUMNS, (0.814, 0.677, 8.76, 0.127, 0.309, 0.070, 0.149, 0.478, 2.57)),
    "(c)": _row(TABLE3_COLUMNS, (0.809, 0.693, 8.20, 0.126, 0.274, 0.103, 0.177, 0.506, 4.20)),
    "(d)": _row(TABLE3_COLUMNS, (0.763, 0.589, 8.57, 0.182, 0.358, 0.135, 0.310, 0.547, 0.65)),
    "(e)": _row(TABLE3_COLUMNS, (0.742, 0.606, 8.73, 0.118, 0.365, 0.161, 0.274, 0.122, 0.88)),
    "TA-WBC": _row(TABLE3_COLUMNS, (0.825, 0.714, 9.00, 0.109, 0.252, 0.042, 0.144, 0.611, 0.56)),
}
ABLATIONS = {
    "(a)": "no exteroception",
    "(b)": "base-centric grid instead of the foot rings",
    "(c)": "flat MLP instead of the hierarchical terrain encoder",
    "(d)": "base-frame EE goal sampling instead of the FCP",
    "(e)": "no distillation gate (one expert labels every state)",
}

# the policy (driver) names of our logs -> the paper's method names; tawbc-reproduce names
# its run directories so; tawbc-report --label adds or overrides entries
DEFAULT_LABELS = {
    "blind-loco": "BL+IK",
    "loco": "PL+IK",
    "blind-wbc": "Blind WBC",
    "wbc": "pi_s",
    "ta-wbc": "TA-WBC",
    "ablation-a": "(a)",
    "ablation-b": "(b)",
    "ablation-c": "(c)",
    "ablation-d": "(d)",
    "ablation-e": "(e)",
}
