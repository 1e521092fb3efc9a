"""The pytest plugin mifluid installs (entry point ``pytest11``): it registers the
``phenomena`` marker that one's own phenomenon tests (:func:`mifluid.study.phenomena.check`)
carry, so that such a test file runs outside this project without an unknown-marker warning,
and deselects nothing (``pytest -m phenomena`` or ``-m "not phenomena"`` choose)."""


def pytest_configure(config):
    config.addinivalue_line("markers", "phenomena: a phenomenon test of mifluid "
                            "(mifluid.study.phenomena.check): a simulation, seconds to minutes")
