"""One table of the refraction ladder beside Mitsuba 3 on several scenes, from ``glfx bench --peers`` runs.

    for s in knot knot_absorbing sphere_capsule prism; do
        glfx bench refraction --peers --scene $s --width 320 --height 240 --frames 1 --out peers-run/$s
    done
    python benchmarks/peers_table.py peers-run/knot peers-run/knot_absorbing peers-run/sphere_capsule peers-run/prism

Each folder's ``bench.md`` holds the peers' section (written by :mod:`glfx.peers.compare`); this
prints, per rung, SSIM against Mitsuba's converged reference, the interleaved frame time and the
ratio of that time to Mitsuba's time to reach SSIM 0.98, scene by scene, and then Mitsuba's own
figures (noise floor, time to 0.98, raster floor).
"""
from __future__ import annotations

import re
import sys
from pathlib import Path

RUNGS = ("single interface", "Wyman 2005", "Oliveira & Brauwers, 16 steps", "Davis & Wyman, k = 2",
         "traced, depth 2", "traced, depth 4", "traced, depth 8", "traced, depth 16")


def parse(folder: Path) -> dict:
    md = (folder / "bench.md").read_text()
    peers = md[md.index("## Peers"):]
    rungs = {}
    for line in peers.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 4 and cells[0] in RUNGS:
            rungs[cells[0]] = (float(cells[1]), float(cells[2]), cells[3])
    floor = re.search(r"noise floor SSIM ([0-9]+\.[0-9]+)", peers)
    t98 = re.search(r"SSIM 0\.98: ([0-9.]+) ms", peers)
    raster = re.search(r"opaque frame of the same meshes ([0-9]+\.[0-9]+) ms", peers)
    load = re.search(r"load average ([0-9]+\.[0-9]) before, ([0-9]+\.[0-9]) after", peers)
    return {"rungs": rungs, "floor": floor and float(floor.group(1)), "t98": t98 and float(t98.group(1)),
            "raster": raster and float(raster.group(1)), "load": load and load.groups()}


def table(folders) -> str:
    runs = {Path(f).name: parse(Path(f)) for f in folders}
    head = "| rung | " + " | ".join(f"{n}: SSIM, ms, / Mitsuba" for n in runs) + " |"
    lines = [head, "|---|" + "---:|" * len(runs)]
    for r in RUNGS:
        cells = []
        for run in runs.values():
            v = run["rungs"].get(r)
            cells.append("-" if v is None else f"{v[1]:.3f}, {v[0]:.0f}, {v[2]}")
        lines.append(f"| {r} | " + " | ".join(cells) + " |")
    lines.append("| Mitsuba: seed-to-seed floor (2 x 2048 spp) | " +
                 " | ".join(f"{run['floor']:.4f}" if run["floor"] else "-" for run in runs.values()) + " |")
    lines.append("| Mitsuba: ms to SSIM 0.98 | " +
                 " | ".join(f"{run['t98']:.0f}" if run["t98"] else "-" for run in runs.values()) + " |")
    lines.append("| pyrender opaque frame, ms | " +
                 " | ".join(f"{run['raster']:.0f}" if run["raster"] else "-" for run in runs.values()) + " |")
    lines.append("| load average during the run | " +
                 " | ".join(f"{run['load'][0]}-{run['load'][1]}" if run["load"] else "-" for run in runs.values()) + " |")
    return "\n".join(lines)


if __name__ == "__main__":
    if len(sys.argv) < 2:
        print(__doc__)
        sys.exit(2)
    print(table(sys.argv[1:]))
