"""The nonlinear studies of notebook 09: identities between the methods, the contact-loss
count, the error table, and the plotting helpers' inputs.

Tolerances: "equal" between two paths of the same discrete system is 1e-10 of the
largest std (round-off: measured 1e-14 to 1e-11 in tests/test_nonlinear_crossing.py);
brute-force against dimension-reduced Monte Carlo 1e-8 (Newton tolerance 1e-10 in both,
measured 3e-10 in the notebook).
"""

import warnings

import numpy as np
import pytest
from scipy.stats import beta as beta_distribution

import vbi
from vbi import studies
from vbi.workbook import plotting

OUTS = ["body_bounce_acc", "contact_force"]


def rel(a, b):
    return float(np.max(np.abs(np.asarray(a) - np.asarray(b))) / np.max(np.abs(b)))


@pytest.fixture(scope="module")
def alpha_one():
    """The method comparison with α = 1: the 'hysteretic' vehicle is the linear one."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vbi.ResolutionWarning)
        lin, nl = studies.nonlinear_pair("simplified", vbi.BoucWen(alpha=1.0), dt=0.05)
        return studies.compare_methods(lin, nl, vbi.Irregularity(omega_max=3.0), n_samples=12, rng=3,
                                       outputs=OUTS)


def test_a_generator_gives_every_run_the_same_samples():
    """rng= as a Generator: the three Monte Carlo runs still share their N samples (one root
    drawn once), as with an int."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vbi.ResolutionWarning)
        lin, nl = studies.nonlinear_pair("simplified", vbi.BoucWen(alpha=1.0), dt=0.05)
        s = studies.compare_methods(lin, nl, vbi.Irregularity(omega_max=3.0), n_samples=6,
                                    rng=np.random.default_rng(3), outputs=OUTS)
    for name in OUTS:
        assert rel(s["brute-force MCS"].std[name][1:], s["linear MCS"].std[name][1:]) < 1e-10, name
        assert rel(s["dimension-reduced MCS"].std[name][1:], s["brute-force MCS"].std[name][1:]) < 1e-8, name


def test_with_alpha_one_every_nonlinear_method_is_its_linear_counterpart(alpha_one):
    s = alpha_one
    assert list(s) == list(studies.METHOD_LABELS)
    for name in OUTS:
        # same discrete system: Gaussian-linearised ETDM is linear ETDM, and the Newton
        # Monte Carlo on the same seeded samples is the linear Monte Carlo
        assert rel(s["Gaussian-linearised ETDM"].std[name], s["linear ETDM"].std[name]) < 1e-10, name
        assert rel(s["brute-force MCS"].std[name][1:], s["linear MCS"].std[name][1:]) < 1e-10, name
        assert rel(s["dimension-reduced MCS"].std[name][1:], s["brute-force MCS"].std[name][1:]) < 1e-8, name
    assert all(s[k].n_samples == 12 for k in ("linear MCS", "brute-force MCS", "dimension-reduced MCS"))


def test_std_errors_measure_a_known_scaling(alpha_one):
    ref = alpha_one["linear ETDM"]
    scaled = vbi.Statistics(t=ref.t, mean=ref.mean, std={k: 1.1 * v for k, v in ref.std.items()},
                            method="etdm")
    rows = studies.std_errors({"a": scaled, "ref": ref}, pairs=[("a", "ref")], axle=1)
    assert [r["output"] for r in rows] == OUTS
    for r in rows:  # σ = 1.1 σ_ref everywhere: every error is +10 %
        for key in ("rms", "peak", "pointwise"):
            assert r[key] == pytest.approx(0.1, rel=1e-12), key
    text = studies.format_std_errors(rows)
    assert "+10.0%" in text and "contact_force" in text
    with pytest.raises(ValueError, match="no statistics labelled 'b'"):
        studies.std_errors({"a": scaled, "ref": ref}, pairs=[("b", "ref")])
    with pytest.raises(ValueError, match="live"):
        studies.std_errors({"a": scaled, "ref": ref}, pairs=[("a", "ref")], live=1.5)


def test_compare_methods_rejects_swapped_or_contact_loss_problems():
    lin, nl = studies.nonlinear_pair("simplified", dt=0.05)
    with pytest.raises(ValueError, match="linear must be a linear problem"):
        studies.compare_methods(nl, nl)
    with pytest.raises(ValueError, match="contact='linear'"):
        studies.compare_methods(lin, nl.replace(contact="loss"))
    with pytest.raises(ValueError, match="secondary must be a vbi.BoucWen"):
        studies.nonlinear_pair("simplified", secondary=0.5)
    with pytest.raises(ValueError, match="n_samples"):
        studies.compare_methods(lin, nl, n_samples=1)


def test_contact_loss_count_is_the_linear_first_passage():
    """A rough band-limited Eq. 56 at 70 m/s: some, not all, crossings lose contact. Until
    its first lift-off a contact-loss crossing is the linear one, so the same samples are
    counted (an exact identity); the interval is Clopper–Pearson's."""
    rough = vbi.Irregularity(gamma=4e-4, omega_max=3.0)
    n = 40
    st = studies.contact_loss_study([40.0, 70.0], "simplified", rough, n_samples=n, rng=1, approach=10.0,
                                    taper=10.0, batch_size=25)
    assert np.array_equal(st.lost, st.linear_lost)
    assert st.lost[0] < st.lost[1] and 0 < st.lost[1] < n
    np.testing.assert_allclose(st.dt, 0.9 * np.pi / (2 * st.speeds * 3.0), rtol=1e-14)
    p = st.lost / n
    np.testing.assert_allclose(st.probability, p, rtol=0, atol=0)
    np.testing.assert_allclose(st.standard_error, np.sqrt(p * (1 - p) / n), rtol=1e-14)
    i = 1
    assert st.lower_95[i] == pytest.approx(beta_distribution.ppf(0.025, st.lost[i], n - st.lost[i] + 1))
    assert st.lower_95[i] < p[i] < st.upper_95[i]
    # the point-in-time Gaussian probability grows with speed and is a probability
    assert 0 <= st.gaussian[0] < st.gaussian[1] <= 1
    # max_t P[X(t) > b] <= P[first passage] <= min(1, E[N⁺]) (rigorous), Poisson below the bound;
    # at 70 m/s the ETDM first passage (0.10) lies inside the Monte Carlo interval (1/40)
    assert np.all(st.gaussian <= st.upcrossing_bound) and np.all(st.poisson <= st.upcrossing_bound)
    assert st.lower_95[1] < st.poisson[1] < st.upper_95[1]
    assert st.poisson[0] < 1e-9 and st.lost[0] == 0
    assert len(st.rows()) == 2 + 2
    with pytest.raises(ValueError):
        st.probability[0] = 0.5  # read-only


def test_contact_loss_upper_bound_with_no_lift_off_and_bad_input():
    smooth = vbi.Irregularity(omega_max=3.0)  # at 20 m/s no wheel comes near lifting off
    st = studies.contact_loss_study([20.0], "simplified", smooth, n_samples=10, approach=10.0, taper=10.0,
                                    check_linear=False)
    assert st.lost[0] == 0 and st.linear_lost is None and st.standard_error[0] == 0
    assert st.upper_95[0] == pytest.approx(1 - 0.025 ** (1 / 10), rel=1e-12)
    with pytest.raises(ValueError, match=r"speeds\[1\]"):
        studies.contact_loss_study([20.0, -5.0], n_samples=10)
    with pytest.raises(ValueError, match="at least one speed"):
        studies.contact_loss_study([], n_samples=10)
    with pytest.raises(ValueError, match="margin"):
        studies.contact_loss_study([20.0], margin=1.5)


def test_plotting_helpers_draw_and_check_their_input(alpha_one):
    p = vbi.paper_problem("simplified", dt=0.05, secondary=vbi.BoucWen())
    res = vbi.simulate(p, vbi.Irregularity().sample(2, rng=0), outputs=["body_bounce"])
    with pytest.raises(ValueError, match="single crossing"):
        plotting.plot_hysteresis(res, "secondary_front")
    one = vbi.simulate(p, vbi.Irregularity().sample(1, rng=0)[0], outputs=["body_bounce"])
    with pytest.raises(ValueError, match="element must be one of"):
        plotting.plot_hysteresis(one, "primary_1")
    ax = plotting.plot_hysteresis(one, "secondary_rear")
    assert len(ax.collections) == 1 and len(ax.collections[0].get_segments()) == p.n_steps
    ax = plotting.plot_method_std(alpha_one, "contact_force", axle=1, span=(1.0, 4.0))
    assert ax.get_title().endswith("axle 2") and len(ax.lines) == len(alpha_one)
