"""The 6-DOF closed-loop kernel is compiled for one signature, whatever calls it.

numba compiles one machine code per argument type (layout and read-only flag included), so a
batch from another vehicle, planet or gust model must not compile a second one (minutes on a first
run); and the report's second process compiles it ahead of its batches with a batch of no run
(:func:`~spaceplane.kernels.closedloop.compile_kernel`), which must be that same signature.
"""

import numpy as np

from spaceplane.kernels import closedloop as ck
from spaceplane.simulation.sixdof_ascent import prepare_sixdof, run_batch_sixdof


def test_every_batch_runs_the_signature_compile_kernel_compiles(nal, nal_toml_text, tmp_path):
    from spaceplane.vehicles import load_vehicle

    ck.compile_kernel()
    assert len(ck.simulate_serial.signatures) == 1
    signature = ck.simulate_serial.signatures[0]
    path = tmp_path / "heavier.toml"  # a user's file: its own tables, loaded from disk
    path.write_text(nal_toml_text.replace("initial_mass_kg = 332500.0", "initial_mass_kg = 365750.0"))
    heavier = load_vehicle(str(path))
    assert heavier.ascent.initial_mass_kg == 365750.0
    for vehicle, options in (
        (nal, {"turbulence": "dryden", "severity": "light"}),
        (nal, {"turbulence": "paper", "severity": "light"}),
        (nal, {"turbulence": "none", "earth": "wgs84"}),
        (heavier, {"turbulence": "dryden", "severity": "moderate", "gains": "step1"}),
    ):
        setup = prepare_sixdof(vehicle, **options)
        run_batch_sixdof(setup, [np.random.default_rng(0)], record=True, chunk=1)
        run_batch_sixdof(setup, [np.random.default_rng(1), np.random.default_rng(2)], record=False)
    assert ck.simulate_serial.signatures == [signature]


def test_kernel_array_copies_only_what_it_must():
    frozen = np.ones((3, 2))
    frozen.flags.writeable = False
    strided = np.ones((4, 6))[:, ::2]
    for a in (frozen, strided, np.arange(3)):
        k = ck.kernel_array(a)
        assert k.dtype == np.float64 and k.flags.c_contiguous and k.flags.writeable
        assert np.array_equal(k, a)
    fresh = np.zeros((2, 2))
    assert ck.kernel_array(fresh) is fresh
