"""The committed notebooks are clean, parameterised, and write their figures.

nbval runs every notebook as committed (``pytest`` collects ``notebooks/`` with
``--nbval-lax``); here each one is also run by papermill, with quick parameters, into a
temporary folder, and must write the figures it promises. Nothing tracked is modified.
"""

import ast
from pathlib import Path

import nbformat
import pytest
from figure_checks import assert_drawn

NOTEBOOKS = Path(__file__).resolve().parent.parent / "notebooks"

#: notebook → (quick parameters for the test, figures it must write)
EXPECTED = {
    "01_vehicle_model_figs01-06.ipynb": ({}, [
        "fig01_vehicle_model.png", "fig02_free_body_conventional.png",
        "fig03_free_body_simplified.png", "fig04_unit_impulse.png", "fig05_flowchart.png",
        "fig06_coupled_system.png"]),
    "02_derivation.ipynb": ({}, ["figS1_vehicle_modes.png"]),
    "03_deterministic_figs07-12.ipynb": ({"dt": 0.05}, [
        "fig07_irregularity_sample.png", "fig08_midspan_displacement.png",
        "fig09_body_displacement.png", "fig10_body_acceleration.png", "fig11_body_pitch.png",
        "fig12_body_pitch_acceleration.png"]),
    "04_random_figs13-18.ipynb": ({"dt": 0.05, "n_samples": 20, "mc_solver": "direct"}, [
        "fig13_mean_midspan_displacement.png", "fig14_std_midspan_displacement.png",
        "fig15_mean_body_displacement.png", "fig16_std_body_displacement.png",
        "fig17_mean_body_acceleration.png", "fig18_std_body_acceleration.png",
        "table1_parameters.png", "timing_etdm_vs_mcs.png"]),
    "05_beyond_the_paper.ipynb": ({"speeds": [20.0, 40.0], "dt": 0.05, "n_total": 40,
                                   "n_values": [10, 20], "dts": [0.04, 0.02], "approach": 40.0,
                                   "unloading_speeds": [20.0], "deck_end_dt": 0.0005},
                                  ["figS2_speed_sweep.png", "figS3_mc_convergence.png",
                                   "figS4_time_step_and_start.png", "figS5_wheel_unloading.png",
                                   "figS6_deck_end.png"]),
    "06_track_spectra.ipynb": ({"example_spectra": ["chinese-hsr"]},
                               ["spectra_psd.png", "spectra_profiles.png", "spectra_paper_example.png"]),
    "07_trains_and_bridges.ipynb": ({"dt": 0.04, "n_samples": 20},
                                    ["trains_space_time.png", "trains_etdm_vs_mcs.png"]),
    "08_resonance.ipynb": ({"n_cars": 2, "speed_min": 370.0, "speed_max": 390.0, "speed_step": 10.0,
                            "check_dt": 0.002, "check_f_cut": 30.0},
                           ["resonance_peak_vs_speed.png", "resonance_histories.png"]),
    "09_nonlinear.ipynb": ({"dt": 0.02, "omega_max": 3.0, "approach": 20.0, "n_samples": 20,
                            "loss_speeds": [70.0], "loss_samples": 20, "loss_omega_max": 5.0},
                           ["nonlinear_hysteresis.png", "nonlinear_std_methods.png",
                            "nonlinear_contact_loss.png"]),
    "10_explorer.ipynb": ({"dt": 0.04}, ["explorer_default.png"]),
    "11_drive_by.ipynb": ({"n_samples": 20, "dt": 0.02}, ["drive_by.png"]),
    "12_en1991_check.ipynb": ({"relative_step": 0.05, "n_cars": 2, "interaction_window": 0.01,
                               "interaction_step": 0.01, "random_speeds": 1, "random_dt": 0.002},
                              ["en1991_acceleration_envelope.png", "en1991_dynamic_enhancement.png",
                               "en1991_interaction.png", "en1991_signature.png"]),
    "13_track.ipynb": ({"n_cars": 1, "wavelengths": [2.0, 120.0], "approach": 10.0, "taper": 5.0,
                        "deck_end_dt": 0.0005},
                       ["track_receptance.png", "track_coach.png", "track_train.png", "track_deck_end.png"]),
}


def test_every_notebook_is_listed():
    assert sorted(p.name for p in NOTEBOOKS.glob("*.ipynb")) == sorted(EXPECTED)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_notebook_is_stripped_with_one_literal_parameters_cell(name):
    nb = nbformat.read(NOTEBOOKS / name, as_version=4)
    assert nb.metadata["kernelspec"]["name"] == "python3"
    code = [c for c in nb.cells if c.cell_type == "code"]
    for cell in code:
        assert cell.outputs == [] and cell.execution_count is None, "commit notebooks stripped"
    tagged = [c for c in nb.cells if "parameters" in c.metadata.get("tags", [])]
    assert len(tagged) == 1 and tagged[0] is code[0], "the first code cell, and only it, is 'parameters'"
    tree = ast.parse(tagged[0].source)
    names = []
    for node in tree.body:
        # typed assignments of literals only: papermill replaces this cell, and the
        # annotations become the text of `papermill --help-notebook`
        assert isinstance(node, ast.AnnAssign), "parameters cell holds `name: type = literal` only"
        ast.literal_eval(node.value)
        names.append(node.target.id)
    assert "output_dir" in names
    quick, _ = EXPECTED[name]
    assert set(quick) <= set(names)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_papermill_run_writes_the_figures(name, tmp_path):
    import papermill as pm

    quick, figures = EXPECTED[name]
    out = tmp_path / "figures"
    pm.execute_notebook(str(NOTEBOOKS / name), str(tmp_path / name),
                        parameters={"output_dir": str(out), **quick}, cwd=str(NOTEBOOKS),
                        kernel_name="python3", progress_bar=False, execution_timeout=600)
    written = sorted(p.name for p in out.glob("*.png"))
    assert written == sorted(figures)
    for f in figures:
        assert_drawn(out / f, min_span=0.3)
