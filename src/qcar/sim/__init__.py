"""The simulated rig and the thesis's experiments, run on it or on the linear models.

Layer rule: imports :mod:`qcar.science` only (``tests/test_layers.py``).

Modules
-------
``rig``          the MuJoCo model of the rig, generated from parameters; named accessors, linearization
``experiment``   the experiment definition, run unchanged on every backend
``controller``   the discrete LTI controller closing an experiment's loop
``sensors``      the simulated backends' sensor models (seeded noise, quantisation)
``backends``     the backends an experiment runs on (linear model, MuJoCo rig), capabilities by type
``runner``       running experiments on a backend, sample by sample or in blocks
``registry``     the registries of experiments, controllers and backends
``catalog``      the thesis's experiments (sine test, step, sine sum, road test)
``signals``      sines, steps, random sine sums, road profiles, ISO 8608 roads
``recording``    the on-disk recording format (CSV + JSON metadata, crash-safe)
``sweep``        stepped-sine measurement of a (closed-loop) frequency response and norm
``fit``          grey-box least-squares fit of the sine test (Table 4.1)
``roadtest``     the closed-loop road tests of §5.2-5.3 and the actuator figures
``parallel``     an ordered map over forked processes, bit-identical to the serial loop
"""

__all__: list[str] = []
