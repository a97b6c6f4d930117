"""flexgrip: flexure-gripper design from hinge geometry to control parameters.

The study library of the `flexgrip` command line in Python (docs/python.md). Every quantity is
SI (m, N, rad, Pa, s); vectors and matrices are NumPy arrays. Errors are flexgrip.Error and its
kinds InputError (a ValueError), NoConvergence, Infeasible and IoError (an OSError): the
command line's exit classes 3 to 6.

    import flexgrip
    study = flexgrip.load_study(set={"hinges.3.thickness": "0.9 mm"})
    table = flexgrip.hinge_table(study)
    print(table.response(3).k0)            # N m/rad
    blm = flexgrip.blm_stage(study, hinges=table)
    print(blm.model.f_bar, blm.grasp.held_percent)
"""

from dataclasses import dataclass
from typing import Optional

from ._flexgrip import *  # noqa: F401,F403  (the extension's classes and functions)
from ._flexgrip import __version__  # noqa: F401
from . import _flexgrip


@dataclass
class RunResult:
    """What `run` computes, stage by stage (each None when its stage was not asked for)."""

    hinges: Optional["_flexgrip.HingeTable"] = None
    hinges_3d: Optional["_flexgrip.HingeTable"] = None
    blm: Optional["_flexgrip.BlmStage"] = None
    model: Optional["_flexgrip.BlmModel"] = None  # the BLM the sensors and control ran on
    sensors: Optional["_flexgrip.SensorStudy"] = None
    sensors_regenerated: Optional["_flexgrip.SensorStudy"] = None
    control: Optional["_flexgrip.ControlCases"] = None
    control_regenerated: Optional["_flexgrip.ControlCases"] = None  # Table III on the regenerated BLM
    creep: Optional["_flexgrip.CreepStage"] = None
    summary: Optional["_flexgrip.DesignSummary"] = None


# the library's stages whose results Python holds (`flexgrip run` adds validation and figures)
RUN_STAGES = ("hinges", "hinges-3d", "creep", "blm", "sensors", "sensors-regenerated", "control")
DEFAULT_STAGES = ("hinges", "blm", "sensors", "control", "creep")


def run(study, stages=DEFAULT_STAGES, dataset=""):
    """The stages of `flexgrip run` in memory (study::run_study, the command line's own graph):
    in its order, each result computed once and fed to the stages after it.

    hinges: the 2-D hinge table, whose hinge models the gripper uses; hinges-3d: the 3-D table at
    small angles; blm: PRBM, regenerated BLM, Fig. 11 comparison and grasp check; sensors and
    control: on the study's dataset (`dataset` overrides it, as --dataset does: auto, thesis,
    regenerated or a file), control also on the regenerated BLM; creep: relaxation table, hold
    and hinge 1's FEM creep. The summary comes from whatever ran.
    """
    unknown = [s for s in stages if s not in RUN_STAGES]
    if unknown:
        raise _flexgrip.InputError(
            "stages: %s is not valid; valid: %s" % (", ".join(unknown), ", ".join(RUN_STAGES)))
    r = RunResult()
    if any(s in stages for s in ("sensors", "sensors-regenerated", "control")):
        r.model = _flexgrip.resolve_dataset(study, dataset)
    results = _flexgrip.run_stages(study, list(stages), r.model)
    for key, value in results.items():
        setattr(r, key.replace("-", "_"), value)
    return r
