"""hpn's targets stack in layers (README, "What is where"): a library's headers and sources
include only the layers below it, so that linking them in this order is enough. inference's
public headers name no model (it links models PRIVATE: only its sources may), and nothing
in python/ or fuzz/ includes the tool.

    python3 tests/layering.py <source dir>     exits 1, listing each include that breaks a rule
"""
import pathlib
import re
import sys

CORE = {"", "internal"}  # hpn/<file>.h and hpn/internal/
# What each layer's public headers (include/hpn/<layer>/) may include, besides the core.
HEADERS = {
    "ode": {"ode"},
    "densities": {"densities"},
    "models": {"ode", "densities", "models"},
    "inference": {"densities", "inference"},
    "worlds": {"ode", "densities", "models", "worlds"},
    "studies": {"ode", "densities", "models", "inference", "worlds", "studies"},
}
# A layer's sources (<layer>/) may also include what they link PRIVATE.
SOURCES = {layer: allowed | ({"models"} if layer == "inference" else set()) for layer, allowed in HEADERS.items()}
INCLUDE = re.compile(r'^\s*#\s*include\s+"hpn/([a-z_]+/)?')


def included_layers(path):
    for number, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
        match = INCLUDE.match(line)
        if match:
            yield number, (match.group(1) or "").rstrip("/")


def main(root):
    broken = []
    for layer in HEADERS:
        for where, allowed in ((root / "include" / "hpn" / layer, HEADERS[layer]), (root / layer, SOURCES[layer])):
            for path in sorted(where.rglob("*")):
                if path.suffix not in (".h", ".cc"):
                    continue
                for number, included in included_layers(path):
                    if included not in CORE and included not in allowed:
                        broken.append(f"{path.relative_to(root)}:{number}: {layer} includes hpn/{included}/")
    core_files = sorted((root / "include" / "hpn").glob("*.h")) + sorted((root / "include" / "hpn" / "internal").glob("*.h"))
    for path in core_files + sorted((root / "src").rglob("*")):
        if path.suffix in (".h", ".cc"):
            for number, included in included_layers(path):
                if included not in CORE:
                    broken.append(f"{path.relative_to(root)}:{number}: the core includes hpn/{included}/")
    for folder in ("python", "fuzz"):
        for path in sorted((root / folder).rglob("*")):
            text = path.read_text(errors="replace") if path.suffix in (".h", ".cc", ".txt") else ""
            # Running the tool's executable is allowed (hpn.run); linking or including it is not.
            if re.search(r'#include "(\.\./)*tool/|target_link_libraries\([^)]*hpn_cli', text):
                broken.append(f"{path.relative_to(root)}: {folder} links or includes the tool")
    link = re.search(r"target_link_libraries\(hpn_inference\s+PUBLIC([^)]*?)PRIVATE", (root / "inference" / "CMakeLists.txt").read_text())
    if link is None or "hpn_models" in link.group(1):
        broken.append("inference/CMakeLists.txt: hpn_inference must link hpn_models PRIVATE")
    if not (root / "include" / "hpn" / "inference").is_dir():
        broken.append(f"{root}: not hpn's source tree")
    for line in broken:
        print(line)
    return 1 if broken else 0


if __name__ == "__main__":
    sys.exit(main(pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()))
