"""The Python API as strict as the command line (issue 31): every value a caller can set or pass
is checked by the validation a study file gets, with the same message after the file's
"SOURCE:LINE: " and as flexgrip.InputError, never as a wrong "feasible" result, a RuntimeError,
NoConvergence or a run that does not end.
"""

import math

import numpy as np
import pytest

import flexgrip as fg

# a study value set on the struct, and the same value --set on the command line: one refusal
STUDY_VALUES = [
    ("gripper.friction", lambda s: setattr(s.gripper, "friction", 5.0), "5", "gripper.friction: 5 is not valid; expected a Coulomb coefficient in [0, 2]"),
    ("object.safety_factor", lambda s: setattr(s, "safety_factor", 0.5), "0.5", "object.safety_factor: 0.5 is not valid; expected 1 to 100"),
    ("monte_carlo.samples", lambda s: setattr(s, "monte_carlo_samples", 10**7), "10000000",
     "monte_carlo.samples: 10000000 is not valid; expected 0..1000000"),
]


@pytest.mark.parametrize("key,edit,value,message", STUDY_VALUES, ids=[v[0] for v in STUDY_VALUES])
def test_a_study_value_out_of_range_is_refused_as_the_cli_refuses_it(cli, key, edit, value, message):
    s = fg.default_study()
    edit(s)
    with pytest.raises(fg.InputError) as e:
        fg.blm_stage(s, samples=5, grasp_samples=5)
    assert str(e.value) == message
    r = cli.run("--set", f"{key}={value}", "sensors")
    assert r.returncode == 3
    assert r.stderr.endswith(message.split(": ", 1)[1] + "\n"), r.stderr


# values no file can hold: the struct's own checks
@pytest.mark.parametrize(
    "edit,message",
    [
        (lambda s: setattr(s, "x_bar", np.full(12, 2.0)), "object.x_bar[1]: 2 m is not valid; expected a finite coordinate within 1 m of the palm"),
        (lambda s: setattr(s, "sigma", np.full(12, -1e-3)), "object.sigma[1]: -0.001 m is not valid; expected a standard deviation of 0 to 1 m"),
        (lambda s: setattr(s, "confidence_level", 0.2), "confidence.level: 0.2 is not valid; expected a value in [0.5, 1)"),
        (lambda s: setattr(s.material, "poisson_ratio", 0.5), "material.poisson_ratio: 0.5 is not valid; expected a value in (-1, 0.5)"),
        (lambda s: setattr(s.hinges[2], "thickness", -1e-3), "hinges[3].thickness: -1 mm is not valid; must be a finite length > 0 mm"),
    ],
    ids=["x_bar", "sigma", "confidence", "poisson", "thickness"],
)
def test_the_struct_is_validated_before_any_stage(edit, message):
    s = fg.default_study()
    edit(s)
    with pytest.raises(fg.InputError) as e:
        fg.regenerate_blm(s)
    assert str(e.value) == message


@pytest.mark.parametrize(
    "obj,field,key",
    [("gripper", "friction", "gripper.friction"), ("material", "youngs_modulus", "material.youngs_modulus"), ("", "mass", "object.mass")],
)
@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_setters_refuse_what_is_not_finite(obj, field, key, bad):
    s = fg.default_study()
    target = getattr(s, obj) if obj else s
    before = getattr(target, field)
    with pytest.raises(fg.InputError) as e:
        setattr(target, field, bad)
    assert str(e.value).startswith(key + ": ")
    assert str(e.value).endswith("is not valid; expected a finite number (SI units)")
    assert getattr(target, field) == before


def test_a_covariance_or_estimate_that_is_no_gaussian_is_refused():
    s = fg.default_study()
    model = fg.load_dataset("thesis")
    x = np.array(model.x_bar)
    P = np.diag(np.full(12, 1e-8))  # 0.1 mm on every parameter
    assert fg.solve_control(model, s, x, P).feasible
    cases = [
        (x, np.full((12, 12), math.nan), "covariance: a matrix with NaN or infinite entries is not valid; expected finite variances, m^2"),
        (x, -P, "covariance: a matrix with the eigenvalue -1e-08 m^2 is not valid; a covariance is positive semi-definite (no negative variance)"),
        (x, P + np.triu(np.full((12, 12), 1e-9), 1), "covariance: a matrix that is not symmetric is not valid; a covariance is symmetric"),
        (np.where(np.arange(12) == 3, math.nan, x), P, "estimate[3]: nan m is not valid; must be finite"),
    ]
    for x_hat, cov, message in cases:
        with pytest.raises(fg.InputError) as e:
            fg.solve_control(model, s, x_hat, cov)
        assert str(e.value) == message


def test_counts_beyond_the_clis_limits_are_refused_at_once():
    s = fg.default_study()
    with pytest.raises(fg.InputError) as e:
        fg.blm_stage(s, samples=5, grasp_samples=10**9)
    assert str(e.value) == "grasp_samples: 1000000000 is not valid; expected 1..100000 objects"
    with pytest.raises(fg.InputError) as e:
        fg.hinge_table(s, hinge=3, angle_intervals=10**9)
    assert str(e.value) == "angle_intervals: 1000000000 is not valid; expected 0..100 curve points per side (0: K0 only)"
    with pytest.raises(fg.InputError) as e:
        fg.hinge_table(s, hinge=3, max_angle=math.nan)
    assert str(e.value) == "max_angle: nan deg is not valid; expected 0 < max_angle < 90 deg"
