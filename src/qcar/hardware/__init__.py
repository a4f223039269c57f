"""Run the experiments of :mod:`qcar.sim.catalog` on a real rig, safely, and on its loopback emulator.

Layer rule: imports :mod:`qcar.science` and :mod:`qcar.sim` only, never
:mod:`qcar.repro` (``tests/test_layers.py``).

Modules, one concept each:

``protocol``     the versioned wire protocol (``PROTOCOL.md`` is its specification)
``transport``    the datagram link (UDP on loopback by default; in-memory for tests)
``config``       the rig configuration file (addresses, sample rate, safety, emulator)
``safety``       limits with margin, ramps, watchdog settings, dry run, emergency stop
``controllers``  controller files, validated before use
``backend``      :class:`~qcar.hardware.backend.HardwareBackend`, the Backend protocol over a transport
``realtime``     interpreter settings for a soft real-time loop, held while a run lasts
``faults``       deterministic fault injection for the emulator
``emulator``     the target side of the protocol with the MuJoCo rig behind it
``conformance``  a scripted host that checks any target against ``PROTOCOL.md``

``target/qcar_target.c`` (with its header) is a reference target in portable
C99 with a linear plant behind it, the starting point of a lab's own target.

See ``README.md`` in this folder ("Running on your rig").
"""

# The API is in the submodules (import them by name); the package itself defines nothing.
__all__: list[str] = []
