#!/usr/bin/env python3
"""The folder dependency rule of the house: each library folder includes only the folders it may
use (its own, and those listed below). Exits 1 naming every include that breaks it."""
import pathlib
import re
import sys

MAY_USE = {
    "core": set(),
    "geometry": {"core"},
    "optics": {"core", "geometry"},
    "raytrace": {"core", "geometry", "optics"},
    "albedo": {"core", "geometry", "raytrace"},
    "sensor": {"core", "geometry"},
    "plot": {"core", "geometry", "sensor"},
    "study": {"core", "geometry", "optics", "raytrace", "albedo", "sensor", "plot"},
    "app": {"core", "geometry", "optics", "raytrace", "albedo", "sensor", "plot", "study"},
    "python": {"core", "geometry", "optics", "raytrace", "albedo", "sensor", "plot", "study"},  # not app/
}
root = pathlib.Path(__file__).resolve().parent.parent
include = re.compile(r'^\s*#\s*include\s+"([a-z_]+)/')
broken = []
for folder, allowed in MAY_USE.items():
    for path in sorted((root / folder).glob("*.[ch]*")):
        for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            m = include.match(line)
            if m and m.group(1) in MAY_USE and m.group(1) != folder and m.group(1) not in allowed:
                broken.append(f"{path.relative_to(root)}:{number}: includes {m.group(1)}/ ({folder}/ may use: "
                              f"{', '.join(sorted(allowed)) or 'nothing'})")
    if folder == "app":
        for path in sorted((root / folder).glob("*")):
            if re.match(r"(run_|plot_)", path.name):
                broken.append(f"{path.relative_to(root)}: app/ holds commands, not run_*/plot_* modules")
print("\n".join(broken) if broken else f"layout: {len(MAY_USE)} folders follow the dependency rule")
sys.exit(1 if broken else 0)
