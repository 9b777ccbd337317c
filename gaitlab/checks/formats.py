"""Check reports as a text table, JSON, or JUnit XML (one test case per check, one suite per gait)."""

from __future__ import annotations

import xml.etree.ElementTree as ET

from gaitlab import strict_json
from gaitlab.checks.result import GaitReport, Status

FORMATS = ("text", "json", "junit")


def format_text(reports: list[GaitReport]) -> str:
    lines = []
    for report in reports:
        lines.append(f"{report.gait}  ({report.source})  {'PASS' if report.passed else 'FAIL'}")
        lines.append(f"  {'check':24s} {'worst':>11s} {'limit':>10s} {'unit':6s} {'t [s]':>7s}  where")
        for r in report.results:
            if r.status is Status.NOT_APPLICABLE:
                lines.append(f"  n/a  {r.name:19s} does not apply: {r.description}")
                continue
            mark = "ok  " if r.status is Status.PASS else "FAIL"
            where = f"phase {r.where.phase_index} '{r.where.phase_name}'" + (
                f", {r.where.detail}" if r.where.detail else ""
            )
            lines.append(
                f"  {mark} {r.name:19s} {r.worst:11.4g} {r.limit:10.4g} {r.unit:6s} {r.where.time_s:7.3f}  {where}"
            )
        lines.append("")
    passed = sum(report.passed for report in reports)
    lines.append(f"{passed} of {len(reports)} gaits pass every check")
    return "\n".join(lines) + "\n"


def format_json(reports: list[GaitReport]) -> str:
    return (
        strict_json.dumps(
            {"passed": all(r.passed for r in reports), "gaits": [r.to_dict() for r in reports]}, indent=2
        )
        + "\n"
    )


def format_junit(reports: list[GaitReport]) -> str:
    suites = ET.Element("testsuites", name="gaitlab check")
    for report in reports:
        failures = sum(r.status is Status.FAIL for r in report.results)
        suite = ET.SubElement(
            suites, "testsuite", name=report.gait, tests=str(len(report.results)), failures=str(failures)
        )
        for r in report.results:
            case = ET.SubElement(suite, "testcase", classname=report.gait, name=r.name, file=report.source)
            if r.status is Status.NOT_APPLICABLE:
                ET.SubElement(case, "skipped", message=f"does not apply: {r.description}")
            elif r.status is Status.FAIL:
                failure = ET.SubElement(
                    case, "failure", message=f"{r.name}: worst {r.worst:.4g} {r.unit}, limit {r.limit:.4g}"
                )
                failure.text = f"at t = {r.where.time_s:.3f} s, phase {r.where.phase_index} '{r.where.phase_name}' {r.where.detail}"
    return ET.tostring(suites, encoding="unicode", xml_declaration=True) + "\n"


def format_reports(reports: list[GaitReport], kind: str) -> str:
    return {"text": format_text, "json": format_json, "junit": format_junit}[kind](reports)
