"""Every packaged FMU, host-built and portable, passes fmpy's and fmutool's validators and the
FMI 2.0 XSD, and exports exactly the 34 FMI 2.0 common and co-simulation functions."""

import pathlib
import re
import subprocess
import sys
import zipfile

import fmpy
import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

from conftest import FMUS, ROOT, fmu_path

BUILDS = ["host", "portable"]
VENV_BIN = pathlib.Path(sys.executable).parent

FMI2_CS_FUNCTIONS = sorted("""
fmi2GetTypesPlatform fmi2GetVersion fmi2SetDebugLogging fmi2Instantiate fmi2FreeInstance
fmi2SetupExperiment fmi2EnterInitializationMode fmi2ExitInitializationMode fmi2Terminate
fmi2Reset fmi2GetReal fmi2GetInteger fmi2GetBoolean fmi2GetString fmi2SetReal fmi2SetInteger
fmi2SetBoolean fmi2SetString fmi2GetFMUstate fmi2SetFMUstate fmi2FreeFMUstate
fmi2SerializedFMUstateSize fmi2SerializeFMUstate fmi2DeSerializeFMUstate
fmi2GetDirectionalDerivative fmi2SetRealInputDerivatives fmi2GetRealOutputDerivatives
fmi2DoStep fmi2CancelStep fmi2GetStatus fmi2GetRealStatus fmi2GetIntegerStatus
fmi2GetBooleanStatus fmi2GetStringStatus
""".split())
FMI2_ME_FUNCTIONS = sorted("""
fmi2EnterEventMode fmi2NewDiscreteStates fmi2EnterContinuousTimeMode fmi2CompletedIntegratorStep
fmi2SetTime fmi2SetContinuousStates fmi2GetDerivatives fmi2GetEventIndicators
fmi2GetContinuousStates fmi2GetNominalsOfContinuousStates
""".split())


@pytest.mark.parametrize("build", BUILDS)
@pytest.mark.parametrize("name", FMUS)
def test_fmpy_validate_cli_finds_no_problem(name, build):
    r = subprocess.run([str(VENV_BIN / "fmpy"), "validate", fmu_path(name, build)], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "No problems found" in r.stdout


@pytest.mark.parametrize("build", BUILDS)
@pytest.mark.parametrize("name", FMUS)
def test_fmpy_validate_fmu_api(name, build):
    assert validate_fmu(fmu_path(name, build)) == []


@pytest.mark.parametrize("build", BUILDS)
@pytest.mark.parametrize("name", FMUS)
def test_fmutool_check_is_clean(name, build):
    r = subprocess.run([str(VENV_BIN / "fmutool"), "-input", fmu_path(name, build), "-check"],
                       capture_output=True, text=True)
    out = r.stdout + r.stderr
    assert r.returncode == 0, out
    assert "compliant with FMI-2.0" in out and "No semantic error" in out, out
    assert "ERROR" not in out and "WARNING" not in out, out


@pytest.mark.parametrize("name", FMUS)
def test_xsd_schema_with_xmllint(name, tmp_path):
    with zipfile.ZipFile(fmu_path(name)) as z:
        z.extract("modelDescription.xml", tmp_path)
    xsd = pathlib.Path(fmpy.__file__).parent / "schema" / "fmi2" / "fmi2ModelDescription.xsd"
    r = subprocess.run(["xmllint", "--noout", "--schema", str(xsd), str(tmp_path / "modelDescription.xml")],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr


@pytest.mark.parametrize("build", BUILDS)
@pytest.mark.parametrize("name", FMUS)
def test_exports_exactly_the_fmi_functions_of_its_interfaces(name, build, tmp_path):
    """34 for a Co-Simulation FMU; 44 (the 10 Model Exchange functions too) for one whose
    modelDescription also declares <ModelExchange>; RigAdapter adds its two extensions."""
    with zipfile.ZipFile(fmu_path(name, build)) as z:
        names = z.namelist()
        assert names[0] == "modelDescription.xml"
        assert f"binaries/linux64/{name}.so" in names
        z.extract(f"binaries/linux64/{name}.so", tmp_path)
    r = subprocess.run(["nm", "-D", "--defined-only", str(tmp_path / "binaries/linux64" / f"{name}.so")],
                       capture_output=True, text=True, check=True)
    symbols = sorted(line.split()[-1] for line in r.stdout.splitlines() if line.strip())
    assert len(FMI2_CS_FUNCTIONS) == 34 and len(FMI2_ME_FUNCTIONS) == 10
    # The two lists are the standard's header, split by interface (fmpy ships fmi2FunctionTypes.h).
    header = (pathlib.Path(__import__("fmpy").__file__).parent / "c-code" / "fmi2FunctionTypes.h").read_text()
    assert set(re.findall(r"(fmi2[A-Z]\w*)TYPE", header)) == set(FMI2_CS_FUNCTIONS + FMI2_ME_FUNCTIONS)
    me = read_model_description(fmu_path(name, build)).modelExchange is not None
    # Beside the FMI functions only RigAdapter's two documented extension functions
    # (rig_adapter::extension: a master cancels a rig's arming and writes ESTOP through them).
    extensions = ["rigAdapterCancelArming", "rigAdapterEmergencyStop", "rigAdapterKeepPortOpen"] if name == "RigAdapter" else []
    assert symbols == sorted(FMI2_CS_FUNCTIONS + (FMI2_ME_FUNCTIONS if me else []) + extensions)
    assert me == (name != "RigAdapter")


def test_committed_descriptions_exist_for_every_fmu():
    assert len(FMUS) >= 4, "dist/catalogue.json lists the FMUs: run fmu-build build"
    for name in FMUS:
        assert (ROOT / "modelDescription" / f"{name}.xml").exists()
