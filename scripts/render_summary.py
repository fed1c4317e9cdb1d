"""Reads the render summary that hydra-fourier prints on stdout (docs/cli.md#output-and-summary).

    from render_summary import time_phases
    t = time_phases(stdout)   # {"wall": 2.64, "startup": 0.33, "load": 0.22, "textures": 1.99, ...,
                              #  "M choice": 0.0, "prepare": 0.0, "render": 0.06, "write": 0.0, "other": 0.0}

The `time` line gives the wall time and the seconds of every phase:
    time         2.64 s wall: 0.33 startup, 0.22 load, 1.99 textures, ..., 0.06 render, 0.00 write, 0.00 other
"""
import re


def parse_time_line(line):
    """The phases of a summary's `time` line (with or without the leading "time") as {name: seconds},
    "wall" included; None when the line is not one."""
    m = re.match(r"\s*(?:time\s+)?([\d.]+) s wall:(.*)$", line)
    if not m:
        return None
    phases = {"wall": float(m.group(1))}
    for item in m.group(2).split(","):
        p = re.match(r"\s*(-?[\d.]+) (\S.*?)\s*$", item)
        if p:
            phases[p.group(2)] = float(p.group(1))
    return phases


def time_phases(stdout):
    """The phases of the `time` line in a render's stdout; None when it has none."""
    for line in stdout.splitlines():
        if line.startswith("time "):
            return parse_time_line(line)
    return None


def preparation_seconds(phases):
    """What the integrator's preparation took: acceleration structure, M choice and the rest."""
    return sum(phases.get(k, 0.0) for k in ("acceleration", "M choice", "prepare"))


def loading_seconds(phases):
    """What reading the scene took: the scene, its meshes and its textures."""
    return phases.get("load", 0.0) + phases.get("textures", 0.0)
