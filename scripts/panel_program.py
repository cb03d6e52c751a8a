#!/usr/bin/env python3
"""Writes the naguri panel program of N cuts that `benches/compile.rs` generates
(`panel_program`), for measuring the release binary: `python3 scripts/panel_program.py
100000 > /tmp/panel100k.carve` (N a multiple of 25)."""
import sys

n = int(sys.argv[1])
passes, rest = n // 1000, n % 1000 // 25
print("units mm\nskills default\n"
      "workpiece surface_z=-18.2 origin=(595, -320) heading=90deg size=(640, 250)\n"
      "travel safe_z=10 speed=100mm/s\nhome at=(400, 0, 250)\nset plane_offset=-5.15\n"
      'use naguri from "std/naguri"')
if passes:
    print(f"for pass in 0..{passes} {{\n  translate (13, 8) {{\n    naguri(rows=40, cols=25, "
          "length=26mm, row_pitch=6mm, col_pitch=24mm, stagger=12mm)\n  }\n}")
if rest:
    print(f"translate (13, 8) {{\n  naguri(rows={rest}, cols=25, length=26mm, row_pitch=6mm, "
          "col_pitch=24mm, stagger=12mm)\n}")
