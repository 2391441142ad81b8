"""The exported FMU (docs/fmu.md) in FMPy: FMI 3.0 and 2.0 pass FMPy's validation (the standard's
XML schemas and its rules), simulate, give the native run's numbers bit for bit, get and set
their state exactly, and answer bad input with an FMI error and a logged message."""

from __future__ import annotations

import math
import shutil
import subprocess
import zipfile

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu
from fmu_driver import Driver, FMICallException

import catenary_rt as crt
from catenary_rt.fmu import export_fmu

VERSIONS = [3, 2]
OUTPUTS = ("contact_point.height", "contact_point.velocity", "contact_point.acceleration",
           "contact_point.force", "contact_point.position", "support.uplift")


def force_at(n: int) -> float:
    """A prescribed force that is not constant: 100 N plus a 1.3 Hz swing of 20 N (dt = 2.5 ms)."""
    return 100.0 + 20.0 * math.sin(2.0 * math.pi * 1.3 * n * 0.0025)


@pytest.fixture(scope="module")
def fmus(tmp_path_factory) -> dict[tuple[int, str], object]:
    directory = tmp_path_factory.mktemp("fmu")
    made = {}
    for fmi in VERSIONS:
        made[(fmi, "force")] = export_fmu("paper-linear", directory / f"force{fmi}.fmu", fmi=fmi)
        made[(fmi, "head_motion")] = export_fmu(
            "en50318-2002-moving", directory / f"head{fmi}.fmu", fmi=fmi, inputs="head_motion")
    return made


@pytest.mark.parametrize("fmi", VERSIONS)
@pytest.mark.parametrize("inputs", ["force", "head_motion"])
def test_fmpy_validation_finds_no_problem(fmus, fmi, inputs):
    assert validate_fmu(str(fmus[(fmi, inputs)])) == []


@pytest.mark.parametrize("fmi", VERSIONS)
def test_fmpy_simulates_it(fmus, fmi):
    result = simulate_fmu(str(fmus[(fmi, "force")]), stop_time=0.25)
    assert result["time"][-1] == pytest.approx(0.25)
    assert len(result) == 101, "one output row per internal step of 2.5 ms"
    assert np.all(result["contact_point.force"] == 100.0) and not result["diverged"].any()
    assert np.all(np.isfinite(result["contact_point.height"]))


def test_the_package_layout_is_fmis(fmus):
    names3 = set(zipfile.ZipFile(fmus[(3, "force")]).namelist())
    names2 = set(zipfile.ZipFile(fmus[(2, "force")]).namelist())
    common = {"modelDescription.xml", "resources/scenario.toml", "resources/export.toml"}
    assert names3 == common | {"binaries/x86_64-linux/catenary_rt.so"}
    assert names2 == common | {"binaries/linux64/catenary_rt.so"}


@pytest.mark.parametrize("fmi", VERSIONS)
def test_prescribed_force_gives_the_native_run_bit_for_bit(fmus, fmi):
    """The FMU steps the same core as the Python API: equal numbers, not close ones."""
    fmu = Driver(fmus[(fmi, "force")])
    fmu.initialize()
    native = crt.Simulation("paper-linear")
    dt = native.time_step
    for n in range(200):
        fmu.set("pantograph.force", force_at(n))
        fmu.step(n * dt, dt)
        native.step(contact_force=force_at(n))
        o = native.observe()
        assert fmu.get(*OUTPUTS) == [
            o["contact_point_height"], o["contact_point_height_rate"], o["contact_point_height_acceleration"],
            force_at(n), o["pantograph_position"], o["support_uplift"][0]], n
    fmu.close()


@pytest.mark.parametrize("fmi", VERSIONS)
def test_a_communication_step_of_several_internal_steps_holds_the_force(fmus, fmi):
    one, four = Driver(fmus[(fmi, "force")], name="one"), Driver(fmus[(fmi, "force")], name="four")
    for d in (one, four):
        d.initialize()
        d.set("pantograph.force", 130.0)
    dt = 0.0025
    for n in range(40):
        one.step(n * dt, dt)
    for n in range(10):
        four.step(4 * n * dt, 4 * dt)
    assert one.get(*OUTPUTS) == four.get(*OUTPUTS)


@pytest.mark.parametrize("fmi", VERSIONS)
def test_get_set_and_serialised_state_continue_exactly(fmus, fmi):
    fmu = Driver(fmus[(fmi, "force")])
    fmu.initialize()
    dt = 0.0025

    def run(first: int, last: int, driver: Driver = fmu) -> list[list[float]]:
        rows = []
        for n in range(first, last):
            driver.set("pantograph.force", force_at(n))
            driver.step(n * dt, dt)
            rows.append(driver.get(*OUTPUTS))
        return rows

    run(0, 100)
    state = fmu.get_state()
    data = fmu.serialize(state)
    uninterrupted = run(100, 200)
    fmu.set_state(state)
    assert run(100, 200) == uninterrupted, "set state, then continue"
    # A fresh instance continues from the serialised bytes alone.
    other = Driver(fmus[(fmi, "force")], name="other")
    other.initialize()
    other.set_state(other.deserialize(data))
    assert run(100, 200, other) == uninterrupted, "deserialised into another instance"
    other.close()
    fmu.close()


@pytest.mark.parametrize("fmi", VERSIONS)
def test_parameters_before_initialisation_and_not_after(fmus, fmi):
    fmu = Driver(fmus[(fmi, "force")])
    fmu.initialize({"load.speed": 50.0, "load.start_position": 630.0})
    assert fmu.get("load.speed", "contact_point.position") == [50.0, 630.0]
    fmu.step(0.0, 0.0025)
    assert fmu.get("contact_point.position") == [630.0 + 50.0 * 0.0025]
    with pytest.raises(FMICallException):
        fmu.set("load.speed", 40.0)
    assert any("set the parameter load.speed" in m and "Stepping" in m for m in fmu.errors()), fmu.messages
    fmu.close()


@pytest.mark.parametrize("fmi", VERSIONS)
def test_bad_input_is_an_fmi_error_with_a_message(fmus, fmi):
    fmu = Driver(fmus[(fmi, "force")])
    fmu.fmu.enterInitializationMode() if fmi == 3 else (fmu.fmu.setupExperiment(), fmu.fmu.enterInitializationMode())
    with pytest.raises(FMICallException):
        fmu.set("load.speed", 500.0)
    assert any("load.speed" in m and "500" in m for m in fmu.errors()), fmu.messages
    fmu.fmu.exitInitializationMode()
    with pytest.raises(FMICallException):
        fmu.set("pantograph.force", float("nan"))
    assert "must be a finite value" in fmu.errors()[-1]
    with pytest.raises(FMICallException):
        fmu.step(0.0, 0.001)
    assert "not a whole multiple of the internal step dt = 0.0025 s" in fmu.errors()[-1]
    with pytest.raises(FMICallException):
        fmu.step(1.0, 0.0025)
    assert "communication point t = 1" in fmu.errors()[-1]
    fmu.step(0.0, 0.0025)  # still usable after refused calls
    fmu.close()


@pytest.mark.parametrize("fmi", VERSIONS)
def test_invalid_scenario_text_fails_instantiation_with_the_named_key(fmus, fmi, tmp_path):
    directory = tmp_path / "unzipped"
    shutil.unpack_archive(fmus[(fmi, "force")], directory, format="zip")
    scenario = directory / "resources" / "scenario.toml"
    scenario.write_text(scenario.read_text().replace("time_step = 0.0025", "time_step = -1.0"))
    with pytest.raises(Exception) as failure:
        Driver(fmus[(fmi, "force")], unzip_directory=str(directory))
    assert "instantiate" in str(failure.value).lower() or "failed" in str(failure.value).lower()


def test_invalid_scenario_message_names_the_key(fmus, tmp_path):
    """The log of a refused instantiation, read through FMI 3.0's logger."""
    directory = tmp_path / "unzipped"
    shutil.unpack_archive(fmus[(3, "force")], directory, format="zip")
    scenario = directory / "resources" / "scenario.toml"
    scenario.write_text(scenario.read_text().replace("time_step = 0.0025", "time_step = -1.0"))
    messages = []
    from fmpy.fmi3 import FMU3Slave

    fmu = FMU3Slave(guid=Driver(fmus[(3, "force")]).description.guid, unzipDirectory=str(directory),
                    modelIdentifier="catenary_rt", instanceName="bad")
    with pytest.raises(Exception):
        fmu.instantiate(logMessage=lambda env, status, category, message: messages.append(message.decode()))
    assert any("integrator.time_step" in m and "-1" in m for m in messages), messages


def test_a_blow_up_sets_diverged_and_says_when(fmus):
    fmu = Driver(fmus[(3, "force")])
    fmu.initialize()
    fmu.set("pantograph.force", 1.0e5)  # 1000 times the design force, on a 100 m domain: blows up
    dt = 0.0025
    n = 0
    with pytest.raises(FMICallException):
        while n < 4000:
            fmu.step(n * dt, dt)
            n += 1
            fmu.set("pantograph.force", 1.0e5 * (-1) ** n)
    assert fmu.diverged()
    assert any("step" in m for m in fmu.errors()), fmu.messages
    fmu.fmu.reset()
    fmu.initialize()
    assert not fmu.diverged()
    fmu.close()


def test_export_errors_are_named(tmp_path):
    with pytest.raises(ValueError, match=r"\[pantograph\]"):
        export_fmu("paper-linear", tmp_path / "x.fmu", inputs="head_motion")
    with pytest.raises(ValueError, match="fmi"):
        export_fmu("paper-linear", tmp_path / "x.fmu", fmi=1)  # type: ignore[arg-type]
    export_fmu("paper-linear", tmp_path / "x.fmu")
    with pytest.raises(FileExistsError):
        export_fmu("paper-linear", tmp_path / "x.fmu")


def test_cli_export_fmu(tmp_path):
    out = tmp_path / "line.fmu"
    run = subprocess.run(["catenary-rt", "export-fmu", "paper-linear", "-o", str(out), "--fmi", "2", "--json"],
                         capture_output=True, text=True, check=True)
    import json

    summary = json.loads(run.stdout)
    assert summary["fmi"] == 2 and summary["inputs"] == "force" and out.is_file()
    bad = subprocess.run(["catenary-rt", "export-fmu", "paper-linear", "-o", str(tmp_path / "h.fmu"),
                          "--inputs", "head-motion"], capture_output=True, text=True)
    assert bad.returncode == 2 and "[pantograph]" in bad.stderr


def test_the_fmu_runs_from_c_through_the_standard_headers(tmp_path):
    """examples/c/fmu_step_time.c (the doStep benchmark) compiles against the standard's function
    types, loads the FMU's binary with dlopen, and its heights equal the C API's bit for bit."""
    import importlib.util
    from pathlib import Path

    spec = importlib.util.spec_from_file_location(
        "fmu_step_time", Path(__file__).resolve().parents[1] / "tools" / "fmu_step_time.py")
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    run = tool.run_c(tool.build_program(tmp_path), tool.unzipped_fmu(tmp_path), 1000)
    assert run["same_heights"] is True and run["periods"] == 900
    assert run["fmu_median_us"] > 0 and run["capi_median_us"] > 0


def test_the_docs_hold_the_generated_variable_table():
    from pathlib import Path

    from catenary_rt.fmu import variables_markdown

    page = (Path(__file__).resolve().parents[1] / "docs" / "fmu.md").read_text()
    start = page.index("<!-- variables: generated -->\n") + len("<!-- variables: generated -->\n")
    assert page[start:page.index("<!-- end of variables -->")] == variables_markdown()


@pytest.mark.parametrize("fmi", VERSIONS)
def test_the_description_lists_the_table(fmus, fmi):
    from fmpy import read_model_description

    from catenary_rt._native import core

    described = {v.name: v for v in read_model_description(str(fmus[(fmi, "force")])).modelVariables}
    for reference, name, causality, unit, _, mode in core().fmu_variables():
        if mode == "head_motion" or (name == "time" and fmi == 2):
            assert name not in described
            continue
        v = described[name]
        assert (v.valueReference, v.causality) == (reference, causality)
        assert (v.unit or "") == unit or (v.type == "Boolean" and unit == "")
