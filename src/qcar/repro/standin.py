"""The simulated stand-ins for the lab rig that the stages share, built from params.yaml.

``sensors()`` is the sensor model of the simulated rig; ``fitted_params()`` the
physical parameters fitted to Table 4.1 by the ``fig_4_6_sine_test_rig`` stage
(the best stand-in for the real rig the thesis's data allow);
``rig_config(params)`` the MuJoCo rig for any parameters.
"""

from __future__ import annotations

from qcar.sim import rig
from qcar.sim.sensors import SensorModel

from qcar.science import models

from qcar.repro import paths, results

FIT_STAGE = "fig_4_6_sine_test_rig"


def sensors() -> SensorModel:
    s = results.params("sensors")
    return SensorModel(noise_std=s["noise_std"], quantum=s["quantum"])


def fitted_params() -> models.QuarterCarParams:
    path = paths.result(FIT_STAGE)
    if not path.exists():
        raise FileNotFoundError(f"{path} is missing: run `dvc repro {FIT_STAGE}` first")
    return models.QuarterCarParams(**results.read_json(path)["values"]["fit"]["params"])


def rig_config(params: models.QuarterCarParams) -> rig.RigConfig:
    return rig.RigConfig.from_params(results.params("rig"), params=params)
