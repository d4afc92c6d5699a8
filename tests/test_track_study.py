"""The track comparison study (vbi.studies.track): physics checks on small crossings."""

import numpy as np
import pytest

import vbi
from vbi.studies import deck_end_study
from vbi.studies.track import (
    CASES,
    deck_end_comparison,
    first_structure_frequency,
    receptance_study,
    track_comparison,
    track_mass_per_length,
)

SPECTRUM = vbi.German("low", wavelengths=(1.0, 120.0))


def stiff_track(spacing=0.1, rail_EI_factor=0.01, scale=1e6):
    """Supports ``scale`` times stiffer per metre, track masses ``scale`` times lighter, one
    rail element per bay; the rail's EI scaled by ``rail_EI_factor``."""
    f = spacing / 0.6
    return vbi.Track.ballasted(sleeper_spacing=spacing, rail_elements_per_bay=1,
                               pad_stiffness=6.5e7 * scale * f, ballast_stiffness=1.3775e8 * scale * f,
                               subballast_stiffness=7.75e7 * scale * f, rail_mass_per_length=121.28 / scale,
                               sleeper_mass=251.0 / scale * f, ballast_mass=531.4 / scale * f,
                               rail_EI=1.3247606e7 * rail_EI_factor)


def small_problem(**kw):
    """A quarter car over a 12 m span at 30 m/s, the deck's modes up to 60 Hz (two)."""
    beam = vbi.Beam(12.0, 3e9, 6e3, n_elements=12, damping=vbi.ModalDamping(0.02))
    options = dict(speed=30.0, contact_stiffness=2.0e8, dt=0.004, approach=3.0, taper=3.0, max_frequency=60.0)
    return vbi.Problem(vbi.quarter_car(), beam, **(options | kw))


def differences(comparison):
    """max abs(difference) of the two cases' mean and std, each over the case without a
    track's peak (the unloading's mean: absolute, it is a fraction of the axle load)."""
    a, b = (comparison.stats[c] for c in CASES)
    out = {}
    for name in a.mean:
        scale = 1.0 if name == "wheel_unloading" else np.max(np.abs(a.mean[name]))
        out[name, "mean"] = np.max(np.abs(a.mean[name] - b.mean[name])) / scale
        out[name, "std"] = np.max(np.abs(a.std[name] - b.std[name])) / np.max(a.std[name])
    return out


@pytest.fixture(scope="module")
def stiff():
    return track_comparison(small_problem(), stiff_track(), SPECTRUM, compression_rtol=None)


def test_a_very_stiff_massless_track_gives_back_the_crossing_without_a_track(stiff):
    """Supports 1e6 times stiffer and the track 1e6 times lighter than the default, sleepers
    every 0.1 m, the rail's EI a hundredth of a 60 kg/m pair's. Measured: deck deflection
    mean 0.59 %, std 0.26 % of their peaks; deck acceleration mean 2.5 %, std 1.2 %; contact
    force std 1.9 %; mean unloading within 0.0014 of the axle load. What remains is the
    rail's bending restraint across the deck ends (next test) and the rail bending between
    rigid sleepers under the wheel (a sleeper-passing excitation at v/l = 300 Hz)."""
    d = differences(stiff)
    assert d["bridge_midspan", "mean"] < 0.01 and d["bridge_midspan", "std"] < 0.005
    assert d["bridge_midspan_acc", "mean"] < 0.04 and d["bridge_midspan_acc", "std"] < 0.02
    assert d["contact_force", "std"] < 0.03 and d["wheel_unloading", "std"] < 0.03
    assert d["wheel_unloading", "mean"] < 2e-3
    # the track's mass is gone: the coupled structure's first frequency is the bridge's
    f = stiff.first_frequency
    assert abs(f["with track"] / f["without track"] - 1) < 3e-3  # measured 1.9e-3 (the rail restraint)


@pytest.mark.slow
def test_what_remains_is_the_rail_bending_restraint_across_the_deck_ends(stiff):
    """A rail ten times less stiff restrains the deck ends ten times less: the deflection's
    difference falls 9.3 times (measured), while the rail bends more between the sleepers
    under the wheel, so the contact force's difference grows (1.9 % to 15 %)."""
    softer = track_comparison(small_problem(), stiff_track(rail_EI_factor=0.001), SPECTRUM,
                              compression_rtol=None)
    d0, d1 = differences(stiff), differences(softer)
    assert 7 < d0["bridge_midspan", "mean"] / d1["bridge_midspan", "mean"] < 13
    assert d1["contact_force", "std"] > 3 * d0["contact_force", "std"]


def test_the_static_start_has_no_start_up_transient():
    """From the coupled static equilibrium the mean contact force on the approach stays
    within 0.4 % of the axle load (measured 0.38 %: the wheel sees the sleepers pass, and
    the equilibrium is static while a moving load has a slope); dropped on the undeflected
    track (the zero start) the same wheel rings with 4.8 % of its load."""
    problem = small_problem()
    comparison = track_comparison(problem, vbi.Track.ballasted(), SPECTRUM)
    G = problem.vehicle.axle_loads[0]
    x = comparison.position("with track")[:, 0]
    mean = comparison.stats["with track"].mean["contact_force"][:, 0]
    assert np.max(np.abs(mean[x < 0])) < 0.005 * G
    zero = vbi.simulate(comparison.problems["with track"].replace(start="zero"), solver="direct",
                        outputs=["contact_force"])
    assert np.max(np.abs(zero["contact_force"][x < 0, 0])) > 0.04 * G
    # the irregularity's taper starts the random part from zero at the first step
    assert comparison.stats["with track"].std["contact_force"][0, 0] == 0.0


def test_the_track_mass_lowers_the_first_frequency_as_the_mass_estimate_says():
    """One coach over a 32 m span (EI 2.8e11 N m², 30 t/m) on the default ballasted track:
    rail, sleepers and ballast are 1425 kg/m; the coupled structure's first frequency is
    f₁ √(μ/(μ + m_t)) within 0.02 % (measured 1.7e-4: the rail's restraint at the ends)."""
    track = vbi.Track.ballasted()
    assert track_mass_per_length(track) == pytest.approx(121.28 + (251.0 + 531.4) / 0.6)
    assert track_mass_per_length(vbi.Track.ballastless()) == pytest.approx(121.28 + 251.0 / 0.6)
    coach = vbi.catalogue_vehicle("ave_s103_intermediate_coach")
    beam = vbi.Beam(32.0, 2.8e11, 3.0e4, n_elements=8)
    problem = vbi.Problem(coach, beam, speed=300 / 3.6, contact_stiffness=2e9, dt=0.0025, approach=5.0)
    f1 = first_structure_frequency(problem)
    assert f1 == pytest.approx(np.pi / (2 * 32.0**2) * np.sqrt(2.8e11 / 3e4), rel=1e-3)
    f_track = first_structure_frequency(problem.replace(track=track))
    estimate = f1 * np.sqrt(3e4 / (3e4 + track_mass_per_length(track)))
    assert abs(f_track / estimate - 1) < 5e-4


def test_the_continuous_rail_smooths_the_abutment_step():
    """One coach at 300 km/h off a 32 m span, Δt = 0.25 ms. Without a track the leading
    wheel unloads by 0.113 at 0.146 m past the end (the velocity-step estimate: 0.123 at
    0.124 m); on the continuous rail the peak near the end is 0.050, within 10 % of the
    largest mean unloading on the deck 2 m clear of its ends (0.046): the step is gone
    (measured)."""
    coach = vbi.catalogue_vehicle("ave_s103_intermediate_coach")
    beam = vbi.Beam(32.0, 2.8e11, 3.0e4, n_elements=8, damping=vbi.ModalDamping(0.01))
    problem = vbi.Problem(coach, beam, speed=300 / 3.6, contact_stiffness=2e9, dt=0.00025, approach=5.0)
    ends = deck_end_comparison(problem, vbi.Track.ballasted())
    alone = deck_end_study(problem)
    np.testing.assert_array_equal(ends.studies["without track"].unloading, alone.unloading)
    peak, where = ends.peak_near_end("without track")
    assert peak == pytest.approx(alone.estimate[0], rel=0.15) and 0.05 < where < 0.25
    with_rail, _ = ends.peak_near_end("with track")
    assert with_rail < 0.5 * peak
    assert with_rail < 1.1 * ends.level_on_deck("with track")
    summary = ends.summary()
    assert [r["peak"] for r in summary["with track"]] == [ends.peak_near_end("with track", a)[0]
                                                          for a in range(4)]


def test_receptance_study_gives_the_static_stiffness_of_the_winkler_beam():
    """At 0.1 Hz the receptance above a sleeper is the static compliance; the continuous
    Winkler beam (support stiffness k/l per metre) gives 8 EI β³, β = (k/(4 l EI))^(1/4):
    the discrete supports are within 0.5 % of it (measured 0.16 % on the deck, 0.10 % on
    the ground)."""
    track = vbi.Track.ballasted()
    study = receptance_study({"ballasted": track}, np.geomspace(0.1, 3000.0, 50))
    for on in ("ground", "deck"):
        beta = (track.support_stiffness(on) / track.sleeper_spacing / (4 * track.rail_EI)) ** 0.25
        assert study.static_stiffness["ballasted", on] == pytest.approx(8 * track.rail_EI * beta**3, rel=5e-3)
        assert study.receptance["ballasted", on, "midspan"].shape == (50,)
    assert study.pinned_pinned_frequency["ballasted"] == track.pinned_pinned_frequency


def test_bad_input_is_refused_before_any_work():
    problem = small_problem()
    with pytest.raises(TypeError, match="track must be a vbi.Track"):
        track_comparison(problem, "ballasted", SPECTRUM)
    with pytest.raises(ValueError, match="k_sigma"):
        track_comparison(problem, vbi.Track.ballasted(), SPECTRUM, k_sigma=-1.0)
    with pytest.raises(ValueError, match="compression_rtol"):
        track_comparison(problem, vbi.Track.ballasted(), SPECTRUM, compression_rtol=0.0)
    with pytest.raises(ValueError, match="bridge@40"):
        track_comparison(problem, vbi.Track.ballasted(), SPECTRUM, deck_output="bridge@40")
    with pytest.raises(TypeError, match="problem must be a vbi.Problem"):
        deck_end_comparison("problem", vbi.Track.ballasted())
    with pytest.raises(ValueError, match="slope_step"):
        deck_end_comparison(problem, vbi.Track.ballasted(), slope_step=0.0)
    with pytest.raises(ValueError, match="frequencies"):
        receptance_study({"b": vbi.Track.ballasted()}, [10.0, 5.0])
    with pytest.raises(ValueError, match="at least one"):
        receptance_study({}, [1.0, 2.0])
    with pytest.raises(TypeError, match="track must be a vbi.Track"):
        receptance_study({"b": None}, [1.0, 2.0])
    loads = vbi.Problem(vbi.MovingLoads([0.0], [1e5]), vbi.Beam(12.0, 3e9, 6e3, n_elements=6), speed=30.0,
                        contact_stiffness=1e9, dt=0.01)
    with pytest.raises(ValueError, match="moving loads"):
        track_comparison(loads, vbi.Track.ballasted(), SPECTRUM)


def test_the_problem_passed_is_left_as_it_was():
    problem = small_problem(track=vbi.Track.ballastless(), start="zero")
    comparison = track_comparison(problem, vbi.Track.ballasted(), SPECTRUM)
    assert problem.track == vbi.Track.ballastless() and problem.start == "zero"
    assert comparison.problems["with track"].track == vbi.Track.ballasted()
    assert comparison.problems["without track"].track is None
    s = comparison.summary()
    assert set(s) == set(CASES)
    peak, axle, where = comparison.unloading_peak("with track")
    assert s["with track"]["unloading_max"] == peak and 0 <= axle < problem.vehicle.n_axles
    with pytest.raises(ValueError, match="case must be one of"):
        comparison.unloading_peak("ballasted")
