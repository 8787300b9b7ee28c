from __future__ import annotations

import xml.etree.ElementTree as ET
from datetime import datetime
from pathlib import Path

from sample_reports import HOSTILE

from grader.reports.junit import junit_xml, write_junit
from grader.reports.model import GradeReport

SUITE_ATTRS = {"name", "tests", "failures", "errors", "time", "timestamp", "hostname"}
CASE_CHILDREN = {"failure", "error", "skipped", "system-out", "system-err"}
SUITE_CHILDREN = {"properties", "testcase", "system-out", "system-err"}


def check_schema_shape(root: ET.Element) -> None:
    """The structure the Ant/Jenkins JUnit schema allows (no lxml here to use the XSD)."""
    assert root.tag == "testsuites"
    for suite in root:
        assert suite.tag == "testsuite" and set(suite.attrib) >= SUITE_ATTRS
        assert {c.tag for c in suite} <= SUITE_CHILDREN
        cases = suite.findall("testcase")
        assert int(suite.get("tests")) == len(cases)
        assert int(suite.get("failures")) == sum(c.find("failure") is not None for c in cases)
        assert int(suite.get("errors")) == sum(c.find("error") is not None for c in cases)
        float(suite.get("time"))
        datetime.fromisoformat(suite.get("timestamp"))
        for p in suite.find("properties"):
            assert p.tag == "property" and set(p.attrib) == {"name", "value"}
        for case in cases:
            assert {"name", "classname", "time"} <= set(case.attrib)
            assert {c.tag for c in case} <= CASE_CHILDREN
            for child in case:
                assert "message" in child.attrib and "type" in child.attrib


def test_one_testcase_per_task_with_failures_and_errors(
    graded: GradeReport, tmp_path: Path
) -> None:
    root = ET.parse(write_junit(graded, tmp_path / "junit.xml")).getroot()
    check_schema_shape(root)
    cases = {c.get("name"): c for c in root.iter("testcase")}
    assert list(cases) == [t.id for t in graded.tasks]
    assert {c.get("classname") for c in cases.values()} == {"salamander-grader"}
    assert len(cases["swim_body_wave"]) == 0
    assert cases["swim_legs"].find("failure").get("type") == "legs_wrong_angle"
    fail = cases["obstacle_avoidance"].find("failure")
    assert "wall_contact" in fail.text and "measured: offset=-0.2" in fail.text
    assert cases["amphibious_course"].find("error") is not None
    assert cases["amphibious_course"].find("failure") is None


def test_properties_carry_the_scores(graded: GradeReport) -> None:
    root = ET.fromstring(junit_xml(graded))
    props = {p.get("name"): p.get("value") for p in root.iter("property")}
    assert props["score"] == "29" and props["max_score"] == "65"
    assert props["swim_legs.score"] == "4" and props["swim_legs.max_score"] == "10"


def test_student_text_survives_escaping_and_bad_characters(graded: GradeReport) -> None:
    raw = junit_xml(graded)
    root = ET.fromstring(raw)  # parses: ]]>, <script>, NUL and ESC did not break it
    fail = next(c for c in root.iter("testcase") if c.get("name") == "obstacle_avoidance")
    text = fail.find("failure").text
    assert '<script>alert("x")</script> ]]>' in text
    assert "\x00" not in text and "\x1b" not in text
    assert b"<script>" not in raw
    assert HOSTILE.replace("\x00", "").replace("\x1b", "") in text


def test_ungradable_is_an_error_testcase_with_the_reason(ungradable: GradeReport) -> None:
    root = ET.fromstring(junit_xml(ungradable, timestamp=datetime(2025, 1, 1)))
    check_schema_shape(root)
    (case,) = root.iter("testcase")
    assert case.get("name") == "submission"
    assert case.find("error").text.startswith("SyntaxError in bob.py")
    assert root.get("errors") == "1"
