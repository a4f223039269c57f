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

__all__ = ["FIT_STAGE", "fitted_params", "rig_config", "sensors"]

FIT_STAGE = "fig_4_6_sine_test_rig"


def sensors() -> SensorModel:
    """The sensor model of the simulated rig (``params.yaml: sensors``).

    Returns
    -------
    qcar.sim.sensors.SensorModel
        Noise standard deviation and quantisation step of each sensor.
    """
    s = results.params("sensors")
    return SensorModel(noise_std=s["noise_std"], quantum=s["quantum"])


def fitted_params() -> models.QuarterCarParams:
    """The physical parameters fitted to Table 4.1 by the ``fig_4_6_sine_test_rig`` stage.

    Returns
    -------
    qcar.science.models.QuarterCarParams
        The fit's parameters.

    Raises
    ------
    FileNotFoundError
        If that stage's result file is missing (the message says which stage to run).
    """
    path = paths.result(FIT_STAGE)
    if not path.exists():
        raise FileNotFoundError(f"{path} is missing: run `dvc repro {FIT_STAGE}` first")
    return models.QuarterCarParams(**results.read_json(path)["values"]["fit"]["params"])


def rig_config(params: models.QuarterCarParams) -> rig.RigConfig:
    """The MuJoCo rig (``params.yaml: rig``) for given physical parameters.

    Parameters
    ----------
    params : qcar.science.models.QuarterCarParams
        The physical parameters.

    Returns
    -------
    qcar.sim.rig.RigConfig
        The rig's configuration.
    """
    return rig.RigConfig.from_params(results.params("rig"), params=params)
