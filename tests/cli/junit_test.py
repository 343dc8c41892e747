#!/usr/bin/python3
"""`coalesce run --junit FILE`: the report parses as XML (a real parser, as a
CI system reads it), has one testcase per criterion with its measured value,
and the failing criterion carries a <failure> with the message.

    junit_test.py COALESCE_EXE
"""
import os
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

# A scripted robot drives 0.6 m east; b stands. The second criterion fails;
# the quote and ampersand in the name must come through escaped.
SCENARIO = """name: "a & 'b' <c>"
duration: 3
world: {arena: {width: 6, height: 4}}
robot_types:
  bot:
    body: {shape: box, size: [0.45, 0.38], mass: 9, wheel_base: 0.33, max_wheel_speed: 0.7, max_force: 25}
    devices: [{kind: bumper}]
robots:
  - {id: a, type: bot, pose: [1.0, 1.0, 0.0]}
  - {id: b, type: bot, pose: [3.0, 2.5, 1.0]}
script:
  - {robot: a, at: 0, left: 0.3, right: 0.3}
  - {robot: a, at: 2, left: 0, right: 0}
expect:
  - {robot: a, position: [1.6, 1.0], within: 0.1}
  - {robot: b, distance: {min: 1.0}}
"""


def main():
    exe = sys.argv[1]
    with tempfile.TemporaryDirectory() as tmp:
        scenario = os.path.join(tmp, "s.yaml")
        with open(scenario, "w") as f:
            f.write(SCENARIO)
        report = os.path.join(tmp, "reports", "s.xml")
        rc = subprocess.run([exe, "run", scenario, "--quiet", "--out", os.path.join(tmp, "out"),
                             "--junit", report]).returncode
        assert rc == 1, f"exit {rc}, expected 1 (an expectation failed)"
        root = ET.parse(report).getroot()  # raises on malformed XML
        assert root.tag == "testsuites", root.tag
        suites = root.findall("testsuite")
        assert len(suites) == 1, suites
        suite = suites[0]
        assert suite.get("name") == "a & 'b' <c>", suite.get("name")
        assert (suite.get("tests"), suite.get("failures")) == ("2", "1"), suite.attrib
        cases = suite.findall("testcase")
        assert len(cases) == 2, cases
        for case in cases:
            measured = [p.get("value") for p in case.iter("property") if p.get("name") == "measured"]
            assert len(measured) == 1 and measured[0], ET.tostring(case)
        passed, failed = cases
        assert passed.find("failure") is None, ET.tostring(passed)
        failure = failed.find("failure")
        assert failure is not None, ET.tostring(failed)
        assert "b distance >= 1" in failure.get("message"), failure.get("message")
        assert "measured" in failure.get("message"), failure.get("message")
        assert not [n for n in os.listdir(os.path.dirname(report)) if n != "s.xml"], "a temporary file was left"
        # Bad input: exit 2 and no report.
        bad = os.path.join(tmp, "bad.yaml")
        with open(bad, "w") as f:
            f.write("world: 3\n")
        bad_report = os.path.join(tmp, "bad.xml")
        rc = subprocess.run([exe, "run", bad, "--junit", bad_report], capture_output=True).returncode
        assert rc == 2 and not os.path.exists(bad_report), rc
    print("junit report ok")


if __name__ == "__main__":
    main()
