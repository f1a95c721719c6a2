"""`villa kinematics`."""

from __future__ import annotations

import json
from pathlib import Path

import click

from villa_cli.main import cli, fail, read_json_object


@cli.command()
@click.option(
    "--joints",
    "joints_file",
    type=click.Path(dir_okay=False, path_type=Path),
    required=True,
    help="JSON object of joint angles in radians; missing joints are 0.",
)
@click.option(
    "--fsr",
    "fsr_file",
    type=click.Path(dir_okay=False, path_type=Path),
    help="JSON object of the eight FSR readings in newtons.",
)
@click.option(
    "--format", "fmt", type=click.Choice(["table", "json"]), default="table", show_default=True
)
@click.option(
    "--frame",
    type=click.Choice(["base", "torso"]),
    default="base",
    show_default=True,
    help="Express the parts in the virtual base or the torso frame.",
)
@click.option(
    "--tie",
    type=click.Choice(["left", "right"]),
    default="right",
    show_default=True,
    help="Stance foot when both feet read the same pressure.",
)
def kinematics(joints_file: Path, fsr_file: Path | None, fmt: str, frame: str, tie: str) -> None:
    """Nao forward kinematics: every body part, the stance foot and both cameras."""
    from engine.kinematics import body_report, fsr_vector, joint_vector
    from engine.kinematics.report import fsr_warnings

    joints = read_json_object(joints_file, "joint")
    fsr = read_json_object(fsr_file, "FSR") if fsr_file else None
    for path, data, check in ((joints_file, joints, joint_vector), (fsr_file, fsr, fsr_vector)):
        try:
            if data is not None:
                check(data)
        except ValueError as exc:
            fail(f"{path}: {exc}")
    report, warnings = body_report(joints, fsr, frame, tie)
    for w in warnings:
        click.echo(f"villa: warning: {joints_file}: {w}", err=True)
    for w in fsr_warnings(fsr or {}):
        click.echo(f"villa: warning: {fsr_file}: {w}", err=True)
    if fsr is None:
        click.echo(
            f"villa: note: no --fsr readings: the stance foot is assumed to be the {tie} foot "
            "(--tie); the virtual base sits under it",
            err=True,
        )
    if fmt == "json":
        click.echo(json.dumps(report, indent=2))
        return
    click.echo(
        f"stance foot: {report['stance_foot']}{'' if fsr is not None else ' (assumed)'}    frame: "
        f"{'virtual base' if frame == 'base' else 'torso'}    (metres, radians)"
    )
    click.echo(f"{'part':<16}{'x':>10}{'y':>10}{'z':>10}{'roll':>10}{'pitch':>10}{'yaw':>10}")
    rows = list(report["parts"].items()) + [
        ("VirtualBase*", report["virtual_base_in_torso"]),
        ("BaseFootprint", report["base_footprint"]),
    ]
    for name, e in rows:
        (x, y, z), (r, p, yw) = e["position"], e["rpy"]
        # + 0.0 turns -0.0 into 0.0 and rounding keeps "-0.0000" for -4e-5 away: no signed zeros
        x, y, z = (round(v, 5) + 0.0 for v in (x, y, z))
        r, p, yw = (round(v, 4) + 0.0 for v in (r, p, yw))
        click.echo(f"{name:<16}{x:>10.5f}{y:>10.5f}{z:>10.5f}{r:>10.4f}{p:>10.4f}{yw:>10.4f}")
    click.echo("* VirtualBase is given in the torso frame.")
