#!/usr/bin/env bash
# Draws docs/architecture/targets.png from the build's own target graph: CMake's --graphviz
# output, reduced to this project's libraries and executables (no tests, no third-party
# targets), each coloured by its layer (cmake/SeedumiLayers.cmake). Needs Debian's graphviz.
# Usage: scripts/architecture_graph.sh [build-dir]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${1:-$here/build}"
out="$here/docs/architecture"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cmake --graphviz="$work/targets.dot" "$build_dir" >/dev/null
python3 - "$work/targets.dot" "$out/targets.dot" <<'PY'
import re, sys
src, dst = sys.argv[1], sys.argv[2]
text = open(src).read()
nodes = dict(re.findall(r'"(node\d+)" \[ label = "([^"]+)"', text))
edges = re.findall(r'"(node\d+)" -> "(node\d+)"', text)
def layer(name):
    if name.startswith("seedumi_widgets"): return "widgets"
    if name.startswith("seedumi_drivers"): return "drivers"
    if name in ("seedumi_core", "seedumi_learn", "seedumi_calibration_types"): return "core"
    if name == "seedumi_pipelines": return "pipelines"
    if name.startswith("seedumi_cli") or name in ("seedumi", "seedumi-calibrate"): return "cli"
    if name.startswith("seedumi_studio") or name == "seedumi-studio": return "studio"
    return None
colour = {"core": "#cfe2f3", "drivers": "#d9ead3", "widgets": "#fff2cc",
          "pipelines": "#f4cccc", "cli": "#d9d2e9", "studio": "#fce5cd"}
rank = ["studio", "cli", "pipelines", "widgets", "drivers", "core"]
keep = {n: l for n, l in nodes.items() if layer(l)}
lines = ["digraph seedumi {", '  rankdir=TB; node [shape=box, style=filled, fontname="Helvetica"];',
         '  label="SEED-UMI Studio: libraries and executables by layer (links point down)"; labelloc=t;']
for lay in rank:
    members = [n for n, l in keep.items() if layer(l) == lay]
    if not members: continue
    lines.append(f'  subgraph "cluster_{lay}" {{ label="{lay}"; style=rounded; color="#999999";')
    for n in members:
        lines.append(f'    "{keep[n]}" [fillcolor="{colour[lay]}"];')
    lines.append("  }")
seen = set()
for a, b in edges:
    if a in keep and b in keep and (a, b) not in seen:
        seen.add((a, b))
        lines.append(f'  "{keep[a]}" -> "{keep[b]}";')
lines.append("}")
open(dst, "w").write("\n".join(lines) + "\n")
PY
dot -Tpng -Gdpi=110 "$out/targets.dot" -o "$out/targets.png"
echo "architecture graph: $out/targets.png"
