"""The Python API as a user meets it at the prompt: names to complete, readable reports."""

import mifluid
from mifluid import Simulation

EXAMPLE = "config/scenes/example.yaml"


def test_the_package_lists_its_names_and_layers():
    names = dir(mifluid)
    assert {"Simulation", "load_scene", "write_netcdf", "io", "engine", "study"} <= set(names)
    assert mifluid.io.trajectory.FrameWriter is not None         # a layer, loaded on first use


def test_a_stability_report_prints_as_mifluid_check_prints_it():
    report = Simulation.from_yaml(EXAMPLE, check_stability=False).stability()
    assert str(report) == report.text() and "np.float64" not in str(report)
    assert "stable" in str(report)
