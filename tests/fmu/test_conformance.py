"""Every FMU under fmu_src/: fmpy validate and fmutool -check clean, complete metadata."""
import xml.etree.ElementTree as ET
import zipfile

import pytest

from satfmu.fmi.conformance import fmpy_problems, fmutool_problems


def model_description(path):
    with zipfile.ZipFile(path) as z:
        return ET.fromstring(z.read("modelDescription.xml"))


def test_fmpy_validate_reports_no_problem(any_fmu):
    assert fmpy_problems(any_fmu) == []


def test_fmutool_check_reports_no_error(any_fmu):
    assert fmutool_problems(any_fmu) == []


def test_every_variable_has_description_explicit_attributes_and_units(any_fmu):
    root = model_description(any_fmu)
    units = {u.get("name") for u in root.iter("Unit")}
    for v in root.iter("ScalarVariable"):
        name = v.get("name")
        assert v.get("description"), name
        assert v.get("causality") and v.get("variability"), name
        if v.get("causality") in ("output", "parameter"):
            assert v.get("initial"), name
        real = v.find("Real")
        if real is not None:
            assert real.get("unit") in units, name


def test_outputs_declare_dependencies_and_initial_unknowns(any_fmu):
    root = model_description(any_fmu)
    variables = list(root.iter("ScalarVariable"))
    outputs = {str(i + 1) for i, v in enumerate(variables) if v.get("causality") == "output"}
    structure = root.find("ModelStructure")
    declared = structure.find("Outputs").findall("Unknown")
    assert {u.get("index") for u in declared} == outputs
    assert all(u.get("dependencies") is not None for u in declared)
    assert {u.get("index") for u in structure.find("InitialUnknowns")} == outputs


def test_no_build_machine_path_in_model_description(any_fmu):
    with zipfile.ZipFile(any_fmu) as z:
        text = z.read("modelDescription.xml").decode()
    for fragment in ("/tmp/", "/work/", "/root/", "/home/", "pythonfmu_", "satfmu_build_"):
        assert fragment not in text
